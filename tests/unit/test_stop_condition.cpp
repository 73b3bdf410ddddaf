#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/stop_condition.hpp"

using namespace sightline;

// Deadlines far from now (hours, days), so that no check depends on how fast the machine is.
constexpr double kHour = 3600.0;

TEST_CASE("a stop condition without a deadline never expires, and its shares have none either",
          "[stop]") {
  const StopCondition none;
  CHECK(none.never());
  CHECK_FALSE(none.expired());
  CHECK_FALSE(none.cancelled());
  CHECK_FALSE(none.should_stop());
  CHECK(none.remaining_s() == std::numeric_limits<double>::infinity());
  CHECK(none.share(0.5, 1.0).never());
  CHECK(none.at_least(1.0).never());
  CHECK(StopCondition::within(std::numeric_limits<double>::infinity()).never());
  CHECK(StopCondition::within(std::nan("")).never());
  // A stage's own cap gives it a deadline.
  const StopCondition capped = none.at_most(kHour);
  CHECK_FALSE(capped.never());
  CHECK(capped.remaining_s() <= kHour);
  CHECK(capped.remaining_s() > kHour - 60);
}

TEST_CASE(
    "a stage's share is a fraction of what is left, with a floor, and never later than the "
    "run's deadline when capped",
    "[stop]") {
  const StopCondition run = StopCondition::within(24 * kHour);
  const StopCondition half = run.share(0.5);
  CHECK(half.remaining_s() <= 12 * kHour);
  CHECK(half.remaining_s() > 12 * kHour - 60);
  CHECK(run.at_most(kHour).remaining_s() <= kHour);
  CHECK(run.at_least(kHour).remaining_s() > 24 * kHour - 60);  // already later: unchanged
  // Past the deadline: expired, and a floor still gives a stage its round.
  const StopCondition over = StopCondition::passed();
  CHECK(over.expired());
  CHECK(over.should_stop());
  CHECK(over.remaining_s() < 0);
  CHECK(StopCondition::within(1e-12).expired());  // below a clock tick: already passed
  CHECK_FALSE(over.share(0.5, kHour).expired());
  CHECK_FALSE(over.at_least(kHour).expired());
  CHECK(over.share(0.5).expired());
  CHECK(over.at_most(kHour).expired());
}

TEST_CASE(
    "the cancel request travels with every share but not to the deadline-only copy or a "
    "latch",
    "[stop]") {
  bool asked = false;
  int calls = 0;
  const StopCondition run = StopCondition::within(kHour).with_cancel([&] {
    ++calls;
    return asked;
  });
  CHECK_FALSE(run.cancelled());
  asked = true;
  CHECK(run.cancelled());
  CHECK(run.should_stop());
  CHECK_FALSE(run.expired());  // cancelled is not a time limit
  CHECK(run.share(0.5).cancelled());
  CHECK(run.at_least(1.0).cancelled());
  CHECK(run.at_most(1.0).cancelled());
  CHECK_FALSE(run.deadline_only().cancelled());
  const int before = calls;
  StopLatch latch(run);
  CHECK_FALSE(latch.expired());
  CHECK(calls == before);  // workers never run the caller's hook
}

TEST_CASE("the run's stop settings: a positive time limit, started when the run begins", "[stop]") {
  StopOptions o;
  CHECK_NOTHROW(o.validate());
  CHECK(o.start(StopCondition::Clock::now()).never());
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    o.time_limit_s = bad;
    try {
      o.validate();
      FAIL("time limit " << bad << " accepted");
    } catch (const ParameterError& e) {
      CHECK(e.key() == "time_limit");
    }
  }
  o.time_limit_s = kHour;
  o.cancel = [] { return true; };
  const StopCondition run = o.start(StopCondition::Clock::now() - std::chrono::hours(2));
  CHECK(run.expired());  // the run began two hours ago
  CHECK(run.cancelled());
}
