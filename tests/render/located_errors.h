// Checking the located errors of the scene readers (file:line:col: what was expected): where a
// piece of text stands, and a read that must fail there.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>

#include "csg/base/input_error.h"

namespace csgrt::testing {

// Where `at` first occurs in text, as 1-based line and column (counted here, independently of
// the reader's own conversion); {0, 0} when it does not occur.
inline std::pair<int, int> LineColumnOf(const std::string& text, const std::string& at) {
  const size_t off = text.find(at);
  if (off == std::string::npos) return {0, 0};
  int line = 1, column = 1;
  for (size_t i = 0; i < off; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// read() throws an InputError at line:col whose message contains `part`; text is the input
// read, shown when there is no error.
inline void ExpectInputErrorAt(const std::function<void()>& read, const std::string& text, int line,
                               int col, const std::string& part) {
  try {
    read();
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), col) << e.what();
    EXPECT_NE(e.message().find(part), std::string::npos) << e.what();
  }
}

}  // namespace csgrt::testing
