// Records of fixed size handed from a producer (a simulation) to a consumer
// (the assessments' accumulations), private to src/roughride/study/.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace roughride::detail {

// Records of `stride` doubles handed from a producer to a consumer in
// blocks, in order: on a second thread (workers = 1), or inline (workers = 0,
// the consumer runs when a block fills). Blocks are recycled, so the run
// allocates a handful of them whatever its length. An exception in the
// consumer is rethrown to the producer by next() or finish().
class BlockPipeline {
 public:
  using Consumer = std::function<void(const double* records, std::size_t count)>;
  BlockPipeline(std::size_t stride, int workers, Consumer consumer)
      : stride_(stride), consumer_(std::move(consumer)), threaded_(workers > 0) {
    current_.reserve(kBlock * stride_);
    if (threaded_) worker_ = std::thread([this] { work(); });
  }
  ~BlockPipeline() {
    if (worker_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        closed_ = true;
      }
      ready_.notify_all();
      worker_.join();
    }
  }
  BlockPipeline(const BlockPipeline&) = delete;
  BlockPipeline& operator=(const BlockPipeline&) = delete;

  // Space for the next record.
  double* next() {
    if (current_.size() + stride_ > kBlock * stride_) hand_over();
    current_.resize(current_.size() + stride_);
    return current_.data() + current_.size() - stride_;
  }
  // Hands over what is left and waits until everything is consumed.
  void finish() {
    hand_over();
    if (!threaded_) return;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      closed_ = true;
      ready_.notify_all();
      done_.wait(lock, [this] { return queue_.empty() && !busy_; });
    }
    worker_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static constexpr std::size_t kBlock = 4096;  // records per block

  void hand_over() {
    if (current_.empty()) return;
    if (!threaded_) {
      consumer_(current_.data(), current_.size() / stride_);
      current_.clear();
      return;
    }
    std::vector<double> fresh;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // At most two blocks in flight: the producer waits rather than queue the whole run.
      done_.wait(lock, [this] { return queue_.size() < 2 || error_; });
      if (error_) std::rethrow_exception(error_);
      queue_.push_back(std::move(current_));
      if (!spare_.empty()) {
        fresh = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    ready_.notify_one();
    fresh.clear();
    fresh.reserve(kBlock * stride_);
    current_ = std::move(fresh);
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      ready_.wait(lock, [this] { return !queue_.empty() || closed_; });
      if (queue_.empty()) return;
      std::vector<double> block = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      lock.unlock();
      try {
        if (!error_) consumer_(block.data(), block.size() / stride_);
      } catch (...) {
        lock.lock();
        error_ = std::current_exception();
        lock.unlock();
      }
      lock.lock();
      busy_ = false;
      spare_.push_back(std::move(block));
      done_.notify_all();
    }
  }

  std::size_t stride_;
  Consumer consumer_;
  bool threaded_;
  std::vector<double> current_;
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable ready_, done_;
  std::deque<std::vector<double>> queue_;
  std::vector<std::vector<double>> spare_;
  bool closed_ = false, busy_ = false;
  std::exception_ptr error_;
};

}  // namespace roughride::detail
