// ChunkedSeries (chunked_series.hpp): a vector's behaviour across chunk boundaries, and a front
// that is freed without moving the rest.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "engine/chunked_series.hpp"

namespace restitution::engine {
namespace {

constexpr std::size_t chunk = ChunkedSeries::chunk;

TEST(ChunkedSeries, HoldsWhatAVectorHoldsAcrossChunks) {
  ChunkedSeries s;
  std::vector<double> v;
  for (std::size_t i = 0; i < 3 * chunk + 17; ++i) {
    s.push_back(0.5 * static_cast<double>(i));
    v.push_back(0.5 * static_cast<double>(i));
  }
  ASSERT_EQ(s.end(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) ASSERT_EQ(s[i], v[i]);
  // Pieces cover a range that straddles chunk boundaries exactly once, in order.
  std::vector<double> seen;
  std::size_t pieces = 0;
  const ChunkedSeries& cs = s;
  cs.for_pieces(chunk - 5, 2 * chunk + 10, [&](std::span<const double> p, std::size_t at) {
    EXPECT_EQ(at, seen.size());
    seen.insert(seen.end(), p.begin(), p.end());
    ++pieces;
  });
  EXPECT_EQ(pieces, 4u);
  ASSERT_EQ(seen.size(), 2 * chunk + 10);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], v[chunk - 5 + i]);
}

TEST(ChunkedSeries, ExtendsWithZerosAndFreesItsFront) {
  ChunkedSeries s;
  s.extend(2 * chunk + 3);
  for (std::size_t i = 0; i < s.end(); ++i) ASSERT_EQ(s[i], 0.0);
  s.for_pieces(chunk - 1, 3, [](std::span<double> p, std::size_t) {
    for (double& x : p) x += 1;
  });
  EXPECT_EQ(s[chunk - 2], 0.0);
  EXPECT_EQ(s[chunk - 1], 1.0);
  EXPECT_EQ(s[chunk + 1], 1.0);
  s.drop_before(chunk + 5);  // the first chunk goes, the second (holding chunk + 5) stays
  EXPECT_EQ(s.begin(), chunk);
  EXPECT_EQ(s[chunk + 1], 1.0);
  EXPECT_THROW(s.for_pieces(chunk - 1, 2, [](std::span<double>, std::size_t) {}), std::logic_error);
  s.drop_before(10 * chunk);  // never past the chunk that holds the end
  EXPECT_EQ(s.begin(), 2 * chunk);
  EXPECT_EQ(s.end(), 2 * chunk + 3);
}

}  // namespace
}  // namespace restitution::engine
