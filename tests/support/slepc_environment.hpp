#pragma once
// One SLEPc session for all tests of a gtest binary (PETSc can be initialised only once per
// process). Include in exactly one translation unit of each binary that needs SLEPc.
#include <gtest/gtest.h>

#include <memory>

#include "stability/slepc_session.hpp"

namespace cqtest {

class SlepcEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { session_ = std::make_unique<cytoquake::stability::SlepcSession>(); }
  void TearDown() override { session_.reset(); }

 private:
  std::unique_ptr<cytoquake::stability::SlepcSession> session_;
};

inline const auto* const kSlepcEnvironment = ::testing::AddGlobalTestEnvironment(new SlepcEnvironment);

}  // namespace cqtest
