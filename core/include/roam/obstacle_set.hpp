// roam/obstacle_set.hpp — a fixed-capacity set of obstacles (no heap, capacity N is a template
// parameter), and the capacity-erased view the avoiders take so that their code does not
// depend on N.
#ifndef ROAM_OBSTACLE_SET_HPP_INCLUDED
#define ROAM_OBSTACLE_SET_HPP_INCLUDED

#include "roam/obstacle.hpp"

namespace roam {

/// Non-owning view of `count` obstacles; what the avoiders evaluate.
template <typename S, int D>
struct ObstacleView {
  const Obstacle<S, D>* data = nullptr;
  int count = 0;

  const Obstacle<S, D>& operator[](int i) const { return data[i]; }
  int size() const { return count; }
};

template <typename S, int D, int N>
class ObstacleSet {
  static_assert(N > 0, "capacity must be positive");

 public:
  static constexpr int capacity = N;

  /// Appends `obs`; returns false (and counts the refusal) when the set is full.
  bool push_back(const Obstacle<S, D>& obs) {
    if (size_ >= N) {
      ++rejected_;
      return false;
    }
    items_[size_++] = obs;
    return true;
  }
  void clear() { size_ = 0; }

  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// Obstacles refused because the set was full.
  std::uint32_t rejected() const { return rejected_; }

  Obstacle<S, D>& operator[](int i) { return items_[i]; }
  const Obstacle<S, D>& operator[](int i) const { return items_[i]; }
  const Obstacle<S, D>* begin() const { return items_; }
  const Obstacle<S, D>* end() const { return items_ + size_; }

  ObstacleView<S, D> view() const { return ObstacleView<S, D>{items_, size_}; }
  operator ObstacleView<S, D>() const { return view(); }  // NOLINT: a set is usable as a view

 private:
  Obstacle<S, D> items_[N];
  int size_ = 0;
  std::uint32_t rejected_ = 0;
};

}  // namespace roam

#endif  // ROAM_OBSTACLE_SET_HPP_INCLUDED
