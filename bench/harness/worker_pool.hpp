// A pool of worker processes for `whirlbench run`: each worker is a child process that reads one
// request line at a time on its stdin and answers each with one line on its stdout, in order.
// The pool starts up to `jobs` workers, hands each the next request when it has answered, and
// closes a worker's stdin when nothing is left for it.
//
// A worker that dies while it holds a request (a signal, an exit, a closed pipe) is an
// infrastructure failure, not an answer: the request is handed once more to a fresh worker; a
// second death ends it as TaskEnd::died_twice. A request that runs longer than the time limit
// has its worker killed (SIGKILL) and ends as TaskEnd::timed_out, without a retry (the same
// request would run as long again). A worker is replaced whenever work remains.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace whirlbench::harness {

struct PoolOptions {
  std::vector<std::string> command;  // a worker's argv; command[0] is the executable's path
  std::string greeting;              // a line sent to every worker before its first request
                                     // (without the newline; empty: none)
  int jobs = 1;                      // workers at once (at most the number of requests)
  double timeout_s = 900.0;          // s, the longest one request may run
};

enum class TaskEnd {
  answered,    // the worker's answer line is in TaskOutcome::answer
  timed_out,   // ran past PoolOptions::timeout_s; its worker was killed
  died_twice,  // two workers died while running it; TaskOutcome::why says how the second ended
};

struct TaskOutcome {
  TaskEnd end = TaskEnd::answered;
  std::string answer;  // answered: the line, without the newline
  std::string why;     // died_twice: "killed by signal 9 (Killed)", "exited with status 3"
};

struct PoolEvents {
  // Each request's end, once per request, in the order they end (index into the requests).
  std::function<void(std::size_t, const TaskOutcome&)> finished;
  // A worker died while running request i for the first time (`why` as above); it runs again.
  std::function<void(std::size_t, const std::string& why)> retrying;
  // Called at least every 200 ms while the pool waits (progress display).
  std::function<void()> tick;
};

// Runs `requests` (one line each, without the newline) through the pool and returns how many
// ended. Returns early when `stop` becomes true (SIGINT): running workers are sent SIGTERM and
// reaped, and the requests still running never end. Throws std::runtime_error when a worker
// cannot be started (pipe, fork) or poll fails.
std::size_t run_worker_pool(const std::vector<std::string>& requests, const PoolOptions& options,
                            const PoolEvents& events, const std::atomic<bool>& stop);

// "killed by signal 9 (Killed)", "exited with status 3": how a waitpid status ended.
std::string describe_exit(int status);

}  // namespace whirlbench::harness
