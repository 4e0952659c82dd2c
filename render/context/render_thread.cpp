#include "render/context/render_thread.h"

#include <array>
#include <stdexcept>
#include <string>

namespace apsis::render {

RenderThread::RenderThread() : thread_([this] { loop(); }) {}

RenderThread::~RenderThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void RenderThread::post(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tasks_.push_back(std::move(task));
  }
  wake_.notify_one();
}

void RenderThread::loop() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping, and nothing left to run
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();  // a packaged_task: its exception goes to its future
  }
}

RenderThread& this_thread_render_thread(int lane) {
  if (lane < 0 || lane >= kRenderLanes) {
    throw std::out_of_range("render lane " + std::to_string(lane) + " of " +
                            std::to_string(kRenderLanes));
  }
  // Destroyed when the calling thread ends (for the main thread: in exit(), before static
  // destructors, so while Mesa is still whole); each render thread's own contexts are destroyed
  // when it ends, on it, as thread_offscreen_context asks.
  thread_local std::array<std::unique_ptr<RenderThread>, kRenderLanes> lanes;
  if (!lanes[lane]) lanes[lane] = std::make_unique<RenderThread>();
  return *lanes[lane];
}

}  // namespace apsis::render
