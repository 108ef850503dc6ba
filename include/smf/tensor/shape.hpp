#pragma once
// Shape: the dimensions of a dense row-major tensor of rank 0-4, and the shape errors every op
// reports (naming the op and both shapes).
#include <array>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace smf {

// Thrown by every op whose inputs have incompatible shapes.
struct ShapeError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

class Shape {
 public:
  static constexpr int kMaxRank = 4;

  Shape() = default;  // rank 0: a scalar with one element
  Shape(std::initializer_list<int64_t> dims) { assign(dims.begin(), dims.end()); }
  explicit Shape(const std::vector<int64_t>& dims) { assign(dims.begin(), dims.end()); }

  int rank() const { return rank_; }
  // Dimension i; negative i counts from the back (-1 is the last).
  int64_t operator[](int i) const { return dims_[index(i)]; }
  int64_t& operator[](int i) { return dims_[index(i)]; }
  int64_t numel() const {
    int64_t n = 1;
    for (int i = 0; i < rank_; ++i) n *= dims_[i];
    return n;
  }
  std::vector<int64_t> dims() const { return {dims_.begin(), dims_.begin() + rank_}; }
  std::string str() const {
    std::string s = "[";
    for (int i = 0; i < rank_; ++i) s += (i ? ", " : "") + std::to_string(dims_[i]);
    return s + "]";
  }
  bool operator==(const Shape& o) const {
    if (rank_ != o.rank_) return false;
    for (int i = 0; i < rank_; ++i)
      if (dims_[i] != o.dims_[i]) return false;
    return true;
  }
  bool operator!=(const Shape& o) const { return !(*this == o); }

  // The shape with dimension `axis` removed (keepdim=false) or set to 1 (keepdim=true).
  Shape reduced(int axis, bool keepdim) const {
    std::vector<int64_t> d = dims();
    if (keepdim) d[axis] = 1;
    else d.erase(d.begin() + axis);
    return Shape(d);
  }

 private:
  template <class It>
  void assign(It begin, It end) {
    rank_ = 0;
    for (It it = begin; it != end; ++it) {
      if (rank_ == kMaxRank) throw ShapeError("Shape: rank above " + std::to_string(kMaxRank));
      if (*it < 0) throw ShapeError("Shape: negative dimension " + std::to_string(*it));
      dims_[rank_++] = *it;
    }
  }
  int index(int i) const {
    int j = i < 0 ? i + rank_ : i;
    if (j < 0 || j >= rank_)
      throw ShapeError("Shape: dimension " + std::to_string(i) + " out of range for rank " +
                       std::to_string(rank_));
    return j;
  }

  int rank_ = 0;
  std::array<int64_t, kMaxRank> dims_{};
};

[[noreturn]] inline void shape_error(const char* op, const std::string& what) {
  throw ShapeError(std::string(op) + ": " + what);
}
[[noreturn]] inline void shape_error(const char* op, const Shape& a, const Shape& b,
                                     const std::string& what = "incompatible shapes") {
  throw ShapeError(std::string(op) + ": " + what + " " + a.str() + " and " + b.str());
}

// Maps a possibly negative axis into [0, rank) or throws naming the op.
inline int normalize_axis(const char* op, int axis, int rank) {
  int a = axis < 0 ? axis + rank : axis;
  if (a < 0 || a >= rank)
    shape_error(op, "axis " + std::to_string(axis) + " out of range for rank " + std::to_string(rank));
  return a;
}

// A tensor seen as [outer, n, inner] around one axis: the layout every axis op works in.
struct AxisSplit {
  int64_t outer = 1, n = 1, inner = 1;
};
inline AxisSplit split_at_axis(const Shape& s, int axis) {
  AxisSplit r;
  for (int i = 0; i < axis; ++i) r.outer *= s[i];
  r.n = s[axis];
  for (int i = axis + 1; i < s.rank(); ++i) r.inner *= s[i];
  return r;
}

// NumPy broadcasting of two shapes, or a ShapeError naming the op and both shapes.
inline Shape broadcast_shapes(const char* op, const Shape& a, const Shape& b) {
  int r = std::max(a.rank(), b.rank());
  std::vector<int64_t> d(r);
  for (int i = 0; i < r; ++i) {
    int ia = a.rank() - r + i, ib = b.rank() - r + i;
    int64_t da = ia >= 0 ? a[ia] : 1, db = ib >= 0 ? b[ib] : 1;
    if (da != db && da != 1 && db != 1) shape_error(op, a, b, "cannot broadcast shapes");
    d[i] = da == 1 ? db : da;
  }
  return Shape(d);
}

}  // namespace smf
