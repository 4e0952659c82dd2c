// Tests of render/context/render_thread: tasks run in order on one thread that is not the
// caller's, their results and exceptions come back through the futures, the thread keeps its GL
// contexts from one task to the next, each calling thread has its own render thread, a render
// thread that is destroyed first runs what it was given, and the tasks of a RenderTasks that is
// destroyed before they start are skipped.
#include "render/context/render_thread.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "render/context/gl_context.h"

namespace apsis::render {
namespace {

TEST(RenderThread, RunsTasksInOrderOnItsOwnThread) {
  RenderThread rt;
  std::vector<int> order;  // written by the render thread only, read after the last get()
  std::vector<std::future<std::thread::id>> ids;
  for (int k = 0; k < 5; ++k) {
    ids.push_back(rt.run([k, &order] {
      // The earlier tasks are slower: a pool would let a later one finish first.
      std::this_thread::sleep_for(std::chrono::milliseconds(5 * (5 - k)));
      order.push_back(k);
      return std::this_thread::get_id();
    }));
  }
  std::vector<std::thread::id> ran_on;
  for (auto& f : ids) ran_on.push_back(f.get());
  for (const auto& id : ran_on) EXPECT_EQ(id, ran_on.front()) << "every task on the same thread";
  EXPECT_NE(ran_on.front(), std::this_thread::get_id());
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(rt.run([] { return 6 * 7; }).get(), 42);
}

TEST(RenderThread, ExceptionsComeOutOfTheFutureAndTheThreadGoesOn) {
  RenderThread rt;
  auto failed = rt.run([]() -> int { throw std::runtime_error("no GL context"); });
  EXPECT_THROW(failed.get(), std::runtime_error);
  EXPECT_EQ(rt.run([] { return 1; }).get(), 1);
}

TEST(RenderThread, KeepsItsGlContextFromOneTaskToTheNext) {
  RenderThread rt;
  auto context_of = [] { return &thread_offscreen_context(GlBackend::egl); };
  GlContext* a = rt.run(context_of).get();
  GlContext* b = rt.run(context_of).get();
  EXPECT_EQ(a, b) << "the context, its programs and textures, are built once a render thread";
}

TEST(RenderThread, EachCallingThreadHasItsOwn) {
  RenderThread* mine = &this_thread_render_thread();
  EXPECT_EQ(mine, &this_thread_render_thread());
  RenderThread* other = nullptr;
  std::thread t([&] {
    other = &this_thread_render_thread();
    // Both alive at once here, so distinct addresses mean distinct render threads.
    EXPECT_NE(other, mine);
    EXPECT_NE(other->run([] { return std::this_thread::get_id(); }).get(),
              mine->run([] { return std::this_thread::get_id(); }).get());
  });
  t.join();
  EXPECT_NE(other, nullptr);
}

TEST(RenderThread, DestroyedFirstRunsWhatItWasGiven) {
  int ran = 0;
  {
    RenderThread rt;
    for (int k = 0; k < 3; ++k) {
      rt.run([&ran] {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        ++ran;
      });
    }
  }  // joins here
  EXPECT_EQ(ran, 3);
}

// Holds a render thread in a task until release() (so that what is given after it waits).
struct Blocker {
  std::promise<void> release_promise;
  std::shared_future<void> released = release_promise.get_future().share();
  std::promise<void> started_promise;
  void block(RenderThread& rt) {
    rt.run([released = released, &started = started_promise] {
      started.set_value();
      released.wait();
    });
    started_promise.get_future().wait();
  }
  void release() { release_promise.set_value(); }
};

TEST(RenderTasks, DestroyedBeforeItsTasksStartSkipsThem) {
  RenderThread rt;
  Blocker blocker;
  blocker.block(rt);
  std::atomic<int> ran{0};
  std::future<int> a, b;
  {
    RenderTasks tasks;
    a = tasks.run(rt, [&ran] { return ++ran; });
    b = tasks.run(rt, [&ran] { return ++ran; });
  }  // the caller leaves (an exception, say) before the thread reached them
  blocker.release();
  EXPECT_THROW(a.get(), AbandonedTask);
  EXPECT_THROW(b.get(), AbandonedTask);
  EXPECT_EQ(rt.run([] { return 7; }).get(), 7) << "what comes next runs";
  EXPECT_EQ(ran.load(), 0) << "neither skipped task ran";
}

TEST(RenderTasks, ReadBeforeItIsDestroyedTheyRunAsGiven) {
  RenderThread rt;
  RenderTasks tasks;
  std::future<int> a = tasks.run(rt, [] { return 6; });
  std::future<void> b = tasks.run(rt, [] {});
  EXPECT_EQ(a.get(), 6);
  EXPECT_NO_THROW(b.get());
}

TEST(RenderTasks, AMovedFromOneAbandonsNothingWhenDestroyed) {
  RenderThread rt;
  Blocker blocker;
  blocker.block(rt);
  std::optional<RenderTasks> from(std::in_place);
  std::future<int> a = from->run(rt, [] { return 8; });
  RenderTasks moved(std::move(*from));
  from.reset();  // destroyed while the task waits behind the blocker
  blocker.release();
  EXPECT_EQ(a.get(), 8);
  EXPECT_EQ(moved.run(rt, [] { return 9; }).get(), 9);
}

TEST(RenderTasks, ATaskAlreadyRunningRunsToItsEnd) {
  RenderThread rt;
  std::promise<void> started, go_on;
  std::future<void> go = go_on.get_future();
  std::future<int> f;
  {
    RenderTasks tasks;
    f = tasks.run(rt, [&] {
      started.set_value();
      go.wait();
      return 5;
    });
    started.get_future().wait();
  }
  go_on.set_value();
  EXPECT_EQ(f.get(), 5);
}

}  // namespace
}  // namespace apsis::render
