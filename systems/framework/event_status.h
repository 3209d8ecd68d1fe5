#pragma once
// EventStatus: what an event (a discrete, unrestricted or initialization update, a publish, a witness handler) or a
// simulator monitor reports. Succeeded is the usual answer; ReachedTermination asks the Simulator to stop at the
// current time (AdvanceTo returns early, saying who asked and why); Failed makes the Simulator throw with the
// message and the system's path. Only the rare statuses carry a message, so the common one allocates nothing.

#include <string>
#include <utility>

namespace palpate {

class System;

class EventStatus {
 public:
  /// Ordered by severity: of the statuses of one event set, the most severe wins.
  enum class Severity { kSucceeded = 0, kReachedTermination = 1, kFailed = 2 };

  EventStatus() = default;
  static EventStatus Succeeded() { return EventStatus(); }
  static EventStatus ReachedTermination(const System* system, std::string message) {
    return EventStatus(Severity::kReachedTermination, system, std::move(message));
  }
  static EventStatus Failed(const System* system, std::string message) {
    return EventStatus(Severity::kFailed, system, std::move(message));
  }

  Severity severity() const { return severity_; }
  bool succeeded() const { return severity_ == Severity::kSucceeded; }
  bool reached_termination() const { return severity_ == Severity::kReachedTermination; }
  bool failed() const { return severity_ == Severity::kFailed; }
  /// The system that reported it (null for a monitor's status, or when the system did not say).
  const System* system() const { return system_; }
  const std::string& message() const { return message_; }

  /// Keeps the more severe of this and other; of two equally severe, the first.
  void KeepMoreSevere(EventStatus other) {
    if (other.severity_ > severity_) *this = std::move(other);
  }
  /// Fills in the reporting system if the status names none.
  void SetSystemIfNone(const System* system) {
    if (system_ == nullptr) system_ = system;
  }

 private:
  EventStatus(Severity severity, const System* system, std::string message)
      : severity_(severity), system_(system), message_(std::move(message)) {}

  Severity severity_ = Severity::kSucceeded;
  const System* system_ = nullptr;
  std::string message_;
};

}  // namespace palpate
