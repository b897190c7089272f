#pragma once
// Assertions on error messages.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

namespace cqtest {

/// Asserts that `message` is non-empty and contains every fragment.
inline void expect_contains(const std::string& message, std::initializer_list<const char*> fragments,
                            const std::string& context) {
  ASSERT_FALSE(message.empty()) << "no error for:\n" << context;
  for (const char* f : fragments) EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' not in: " << message;
}

}  // namespace cqtest
