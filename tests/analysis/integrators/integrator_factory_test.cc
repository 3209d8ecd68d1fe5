// MakeIntegrator / IntegratorNames: every name makes its integrator; an unknown name says what is known.

#include <gtest/gtest.h>

#include <stdexcept>

#include "systems/analysis/integrator.h"

namespace palpate {
namespace {

TEST(IntegratorFactoryTest, EveryNameMakesItsIntegrator) {
  ASSERT_EQ(IntegratorNames().size(), 7u);
  for (const std::string& name : IntegratorNames()) {
    auto integrator = MakeIntegrator(name);
    ASSERT_NE(integrator, nullptr);
    EXPECT_EQ(integrator->name(), name);
    EXPECT_EQ(integrator->is_one_step(), name != "cvode-bdf" && name != "cvode-adams") << name;
  }
}

TEST(IntegratorFactoryTest, UnknownNameListsTheKnownOnes) {
  try {
    MakeIntegrator("cvode-bfd");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"cvode-bfd\""), std::string::npos) << m;
    for (const std::string& name : IntegratorNames()) EXPECT_NE(m.find(name), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace palpate
