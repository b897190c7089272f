#include "apps/analysis_queue.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace cytoquake::app {
namespace {

TEST(AnalysisQueue, FillsTheAnalysisProcessesInTurnThenTakesTheWorkItself) {
  AnalysisQueue q(3, 2);  // processes 1 and 2, two configurations each
  EXPECT_EQ(q.dispatch(), 1);
  EXPECT_EQ(q.dispatch(), 2);
  EXPECT_EQ(q.dispatch(), 1);
  EXPECT_EQ(q.dispatch(), 2);
  EXPECT_EQ(q.dispatch(), 0);  // both full: process 0 analyses it
  EXPECT_EQ(q.dispatch(), 0);
  q.returned(2);
  EXPECT_EQ(q.in_flight(2), 1);
  EXPECT_EQ(q.dispatch(), 2);  // the one with room, though process 1 is next in turn
  EXPECT_EQ(q.dispatch(), 0);
  q.returned(1);
  q.returned(2);
  EXPECT_EQ(q.dispatch(), 1);
  EXPECT_EQ(q.dispatch(), 2);
}

TEST(AnalysisQueue, OneAnalysisProcessAheadOfTheSimulation) {
  // The streamed run's usual case with two processes: an analysis takes ten cycles or more.
  AnalysisQueue q(2, 2);
  int here = 0;
  for (int cycle = 0; cycle < 24; ++cycle) {
    if (cycle % 10 == 9) q.returned(1);  // a result now and then
    here += q.dispatch() == 0;
  }
  EXPECT_EQ(q.in_flight(1), 2);
  EXPECT_EQ(here, 24 - 2 - 2);  // two results came back, two are in flight
}

TEST(AnalysisQueue, OneProcessAnalysesEverythingItself) {
  AnalysisQueue q(1, 2);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(q.dispatch(), 0);
}

TEST(AnalysisQueue, BadArgumentsAndUnbalancedReturnsThrow) {
  EXPECT_THROW(AnalysisQueue(0, 2), std::invalid_argument);
  EXPECT_THROW(AnalysisQueue(2, 0), std::invalid_argument);
  AnalysisQueue q(2, 1);
  EXPECT_THROW(q.returned(1), std::logic_error);  // nothing in flight
  EXPECT_THROW(q.returned(0), std::logic_error);
  EXPECT_THROW(q.returned(2), std::logic_error);
  EXPECT_EQ(q.dispatch(), 1);
  q.returned(1);
  EXPECT_THROW(q.returned(1), std::logic_error);
}

}  // namespace
}  // namespace cytoquake::app
