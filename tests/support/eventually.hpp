#pragma once
// Polls a condition until it holds or a time limit passes; its last answer.

#include <chrono>
#include <thread>

namespace vfreg::testing {

template <class Pred>
bool eventually(Pred&& p, std::chrono::milliseconds limit = std::chrono::seconds(5),
                std::chrono::milliseconds step = std::chrono::milliseconds(10)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(step);
  }
  return p();
}

}  // namespace vfreg::testing
