// Tests for core/edit_distance: the edits between two words, for "did you mean".
#include "core/edit_distance.h"

#include <gtest/gtest.h>

namespace grader {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("check", "check"), 0u);
  EXPECT_EQ(edit_distance("chek", "check"), 1u);            // one left out
  EXPECT_EQ(edit_distance("aTexCoords", "aTexCoord"), 1u);  // one too many
  EXPECT_EQ(edit_distance("uLightAmbiant", "uLightAmbient"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("uKa", "uKd"), 1u);
}

}  // namespace
}  // namespace grader
