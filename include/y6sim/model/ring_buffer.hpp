// A small FIFO ring buffer for sensor and filter histories (GPS truth samples, estimator states).
//
// Elements are indexed from the oldest (0) to the newest (size() - 1). The storage is allocated
// at construction and doubled only when a push finds it full, so a history whose length is
// bounded (the usual case: samples older than a fixed horizon are popped) stops allocating after
// its first few pushes. Not thread-safe; owned by one component.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace y6sim {

template <class T>
class RingBuffer final {
 public:
  explicit RingBuffer(std::size_t capacity = 64) : data_(capacity > 0 ? capacity : 1) {}

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return data_.size(); }

  /// Element i counted from the oldest (unchecked).
  T& operator[](std::size_t i) { return data_[(head_ + i) % data_.size()]; }
  const T& operator[](std::size_t i) const { return data_[(head_ + i) % data_.size()]; }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  void push_back(const T& value) {
    if (size_ == data_.size()) grow();
    data_[(head_ + size_) % data_.size()] = value;
    ++size_;
  }
  void pop_front() {
    if (size_ == 0) throw std::logic_error("RingBuffer::pop_front on an empty buffer");
    head_ = (head_ + 1) % data_.size();
    --size_;
  }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  void grow() {
    std::vector<T> bigger(2 * data_.size());
    for (std::size_t i = 0; i < size_; ++i) bigger[i] = (*this)[i];
    data_ = std::move(bigger);
    head_ = 0;
  }

  std::vector<T> data_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace y6sim
