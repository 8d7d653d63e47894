#pragma once
// A long sequence of doubles x_i, i in [begin, end), held in fixed chunks of 2^16: it grows
// without moving what it holds (a vector's doubling would hold old and new storage at once, at
// 10^8 cells several GB) and frees its front once nothing reads it (the relaxed convolution's
// outputs before the current cell). Indices are absolute; new entries are zero.
#include <algorithm>
#include <cstddef>
#include <deque>
#include <memory>
#include <span>
#include <stdexcept>
#include <type_traits>

namespace restitution::engine {

class ChunkedSeries {
 public:
  static constexpr std::size_t chunk_bits = 16, chunk = std::size_t{1} << chunk_bits;

  std::size_t begin() const noexcept { return first_chunk_ << chunk_bits; }  // rounded down
  std::size_t end() const noexcept { return end_; }

  // Holds [begin, end) with end >= `end` afterwards (new entries zero).
  void extend(std::size_t end) {
    while ((first_chunk_ + chunks_.size()) << chunk_bits < end) {
      chunks_.push_back(std::make_unique<double[]>(chunk));  // value-initialised: zeros
    }
    if (end > end_) end_ = end;
  }
  void push_back(double x) {
    extend(end_ + 1);
    (*this)[end_ - 1] = x;
  }
  // Frees the chunks wholly below `index`.
  void drop_before(std::size_t index) {
    while (!chunks_.empty() && (first_chunk_ + 1) << chunk_bits <= index &&
           (first_chunk_ + 1) << chunk_bits <= end_) {
      chunks_.pop_front();
      ++first_chunk_;
    }
  }
  double& operator[](std::size_t i) noexcept {
    return chunks_[(i >> chunk_bits) - first_chunk_][i & (chunk - 1)];
  }
  double operator[](std::size_t i) const noexcept {
    return chunks_[(i >> chunk_bits) - first_chunk_][i & (chunk - 1)];
  }
  // fn(std::span<double> piece, std::size_t offset) over [first, first + count) in contiguous
  // pieces, offset = the piece's start minus first (std::span<const double> on a const series).
  template <class F>
  void for_pieces(std::size_t first, std::size_t count, F&& fn) {
    pieces(*this, first, count, fn);
  }
  template <class F>
  void for_pieces(std::size_t first, std::size_t count, F&& fn) const {
    pieces(*this, first, count, fn);
  }

 private:
  std::deque<std::unique_ptr<double[]>> chunks_;
  std::size_t first_chunk_ = 0, end_ = 0;

  template <class Self, class F>
  static void pieces(Self& self, std::size_t first, std::size_t count, F& fn) {
    if (first < self.begin() || first + count > self.end_)
      throw std::logic_error("ChunkedSeries: range not held");
    for (std::size_t done = 0; done < count;) {
      const std::size_t i = first + done, in_chunk = chunk - (i & (chunk - 1));
      const std::size_t take = std::min(in_chunk, count - done);
      // (unique_ptr does not pass const on: a const series hands out const pieces itself)
      using Value = std::conditional_t<std::is_const_v<Self>, const double, double>;
      Value* p = &self.chunks_[(i >> chunk_bits) - self.first_chunk_][i & (chunk - 1)];
      fn(std::span<Value>(p, take), done);
      done += take;
    }
  }
};

}  // namespace restitution::engine
