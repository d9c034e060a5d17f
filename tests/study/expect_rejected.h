#pragma once
// Shared by the study-input tests: a study file must be refused with a message naming what is
// wrong (file, key, allowed range).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "design/study/input.h"

namespace design::study::testing {

// Expects `fn` to throw a StudyFileError whose message contains every fragment.
template <typename Fn>
void ExpectRejected(Fn fn, const std::vector<std::string>& fragments) {
  try {
    fn();
    ADD_FAILURE() << "expected a StudyFileError";
  } catch (const StudyFileError& e) {
    for (const auto& f : fragments) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
          << "message: " << e.what() << "\nmissing: " << f;
    }
  }
}

}  // namespace design::study::testing
