#include <doctest/doctest.h>

#include "smf/tensor/shape.hpp"

using smf::Shape;

TEST_CASE("Shape basics and negative indices") {
  Shape s{2, 3, 4};
  CHECK(s.rank() == 3);
  CHECK(s.numel() == 24);
  CHECK(s[-1] == 4);
  CHECK(s.str() == "[2, 3, 4]");
  CHECK(Shape{}.numel() == 1);
  CHECK(s.reduced(1, false) == Shape{2, 4});
  CHECK(s.reduced(1, true) == Shape{2, 1, 4});
  CHECK_THROWS_AS(Shape({1, 2, 3, 4, 5}), smf::ShapeError);
  CHECK_THROWS_AS(s[3], smf::ShapeError);
}

TEST_CASE("broadcast_shapes follows NumPy and names both shapes on mismatch") {
  CHECK(smf::broadcast_shapes("add", Shape{4, 1, 3}, Shape{5, 1}) == Shape{4, 5, 3});
  CHECK(smf::broadcast_shapes("add", Shape{}, Shape{2, 2}) == Shape{2, 2});
  CHECK_THROWS_WITH_AS(smf::broadcast_shapes("add", Shape{2, 3}, Shape{4}),
                       "add: cannot broadcast shapes [2, 3] and [4]", smf::ShapeError);
}
