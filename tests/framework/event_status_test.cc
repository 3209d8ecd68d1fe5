// EventStatus (systems/framework/event_status.h): the three severities, the most severe of several statuses kept
// (the first of equal ones), and the system that reported it.
#include "systems/framework/event_status.h"

#include <gtest/gtest.h>

#include "systems/primitives/constant.h"

namespace palpate {
namespace {

TEST(EventStatusTest, SeveritiesAndTheirFields) {
  const EventStatus ok;
  EXPECT_TRUE(ok.succeeded());
  EXPECT_FALSE(ok.failed());
  EXPECT_FALSE(ok.reached_termination());
  EXPECT_EQ(ok.system(), nullptr);
  EXPECT_EQ(ok.message(), "");
  Constant block(Eigen::VectorXd::Zero(1));
  const EventStatus end = EventStatus::ReachedTermination(&block, "held for 2 s");
  EXPECT_TRUE(end.reached_termination());
  EXPECT_EQ(end.severity(), EventStatus::Severity::kReachedTermination);
  EXPECT_EQ(end.system(), &block);
  EXPECT_EQ(end.message(), "held for 2 s");
  const EventStatus bad = EventStatus::Failed(&block, "NaN force");
  EXPECT_TRUE(bad.failed());
  EXPECT_GT(static_cast<int>(bad.severity()), static_cast<int>(end.severity()));
}

TEST(EventStatusTest, KeepsTheMostSevereAndTheFirstOfEqualOnes) {
  EventStatus s;
  s.KeepMoreSevere(EventStatus::ReachedTermination(nullptr, "first"));
  s.KeepMoreSevere(EventStatus::ReachedTermination(nullptr, "second"));
  EXPECT_EQ(s.message(), "first");
  s.KeepMoreSevere(EventStatus::Failed(nullptr, "bad"));
  s.KeepMoreSevere(EventStatus::Succeeded());
  EXPECT_TRUE(s.failed());
  EXPECT_EQ(s.message(), "bad");
}

TEST(EventStatusTest, SetSystemIfNoneKeepsTheReporter) {
  Constant a(Eigen::VectorXd::Zero(1)), b(Eigen::VectorXd::Zero(1));
  EventStatus s = EventStatus::Failed(nullptr, "x");
  s.SetSystemIfNone(&a);
  EXPECT_EQ(s.system(), &a);
  s.SetSystemIfNone(&b);
  EXPECT_EQ(s.system(), &a);
}

}  // namespace
}  // namespace palpate
