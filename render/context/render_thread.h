// render/context/render_thread.h: a thread that draws. It owns its GL contexts (each
// thread_offscreen_context() it asks for lives on it) and runs the tasks given to it in order, so
// the caller can do other work while the 3-D views are drawn: a briefing lays out its Cairo
// plots meanwhile, and the `apsis brief` command creates the context, compiles the shaders and
// uploads the Earth maps while the event is being decided. On a 2-core machine that is most of
// the render setup off the briefing's critical path (bench/brief_bench.cpp measures it).
//
// Each calling thread has kRenderLanes render threads (this_thread_render_thread(lane)), kept
// until the caller ends: a nightly worker's contexts, shaders and textures then live as long as
// the worker, as they did when the worker drew on its own thread. Two lanes, because llvmpipe
// JIT-compiles a program's variants on the thread that draws: a briefing's two views on two
// lanes compile theirs on both cores at once.
#pragma once
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>

namespace apsis::render {

class RenderThread {
 public:
  RenderThread();
  // Runs the tasks already given, then joins.
  ~RenderThread();
  RenderThread(const RenderThread&) = delete;
  RenderThread& operator=(const RenderThread&) = delete;

  // Runs `task` on the render thread after the tasks given before it; its result, or the
  // exception it threw, comes out of the future. The task must own what it reads (capture by
  // value): the caller may leave before the task has run.
  template <class F>
  std::future<std::invoke_result_t<F>> run(F task) {
    using R = std::invoke_result_t<F>;
    auto packaged = std::make_shared<std::packaged_task<R()>>(std::move(task));
    std::future<R> result = packaged->get_future();
    post([packaged] { (*packaged)(); });
    return result;
  }

 private:
  void post(std::function<void()> task);
  void loop();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::thread thread_;
};

// What the future of a task of an abandoned RenderTasks holds when the task was skipped.
struct AbandonedTask : std::runtime_error {
  AbandonedTask() : std::runtime_error("render task skipped: its caller left without its result") {}
};

// Tasks one caller gives to render threads and means to read: when it is destroyed (the caller
// leaves, on an exception say, a briefing whose decision JSON turns out malformed after its
// views were started), the tasks that have not started are skipped instead of drawing for
// nobody, ahead of what the thread is given next. A task already running runs to its end.
class RenderTasks {
 public:
  RenderTasks() = default;
  ~RenderTasks() {
    if (abandoned_) abandoned_->store(true);
  }
  RenderTasks(RenderTasks&&) = default;
  RenderTasks& operator=(RenderTasks&&) = delete;
  RenderTasks(const RenderTasks&) = delete;
  RenderTasks& operator=(const RenderTasks&) = delete;

  // `thread.run(task)`, skipped (its future then holding AbandonedTask) when this is destroyed
  // before the task starts.
  template <class F>
  std::future<std::invoke_result_t<F>> run(RenderThread& thread, F task) {
    return thread.run([abandoned = abandoned_, task = std::move(task)]() mutable {
      if (abandoned->load()) throw AbandonedTask();
      return task();
    });
  }

 private:
  std::shared_ptr<std::atomic<bool>> abandoned_ = std::make_shared<std::atomic<bool>>(false);
};

inline constexpr int kRenderLanes = 2;

// This thread's render thread number `lane` (0 to kRenderLanes - 1), started on first use and
// joined when this thread ends. Each lane has its own GL contexts.
RenderThread& this_thread_render_thread(int lane = 0);

}  // namespace apsis::render
