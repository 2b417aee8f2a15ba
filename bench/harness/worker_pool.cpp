#include "harness/worker_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <stdexcept>

namespace whirlbench::harness {

namespace {

using Clock = std::chrono::steady_clock;

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;
  std::string buffer;
  int current = -1;  // index of the request it runs, -1 when idle
  Clock::time_point started{};
};

Worker spawn_worker(const std::vector<std::string>& command) {
  if (command.empty()) throw std::runtime_error("worker pool: no worker command");
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  std::vector<char*> argv;
  for (const auto& a : command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    ::signal(SIGINT, SIG_DFL);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(in[0]);
  ::close(out[1]);
  Worker w;
  w.pid = pid;
  w.to = in[1];
  w.from = out[0];
  return w;
}

bool send_line(int fd, const std::string& line) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// SIGPIPE ignored while the pool runs: a write to a worker that died fails with EPIPE (its EOF is
// then read by the poll loop) instead of killing this process.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    sigaction(SIGPIPE, &ign, &old_);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &old_, nullptr); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction old_ {};
};

class Pool {
 public:
  Pool(const std::vector<std::string>& requests, const PoolOptions& options,
       const PoolEvents& events)
      : requests_(requests), options_(options), events_(events), deaths_(requests.size(), 0) {}

  std::size_t run(const std::atomic<bool>& stop) {
    const int jobs = static_cast<int>(std::min<std::size_t>(
        static_cast<std::size_t>(std::max(options_.jobs, 1)), requests_.size()));
    for (int j = 0; j < jobs; ++j) workers_.push_back(start());
    while (ended_ < requests_.size() && !stop) step();
    for (auto& w : workers_) {
      if (w.to >= 0) ::close(w.to);
      if (stop) ::kill(w.pid, SIGTERM);
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      ::close(w.from);
    }
    return ended_;
  }

 private:
  Worker start() {
    Worker w = spawn_worker(options_.command);
    if (!options_.greeting.empty()) send_line(w.to, options_.greeting + "\n");
    assign(w);
    return w;
  }

  void end(std::size_t i, TaskOutcome outcome) {
    ++ended_;
    if (events_.finished) events_.finished(i, outcome);
  }

  // The next request for `w`: a retry first, then the next new one; none left closes its stdin.
  void assign(Worker& w) {
    std::size_t i;
    if (!retry_.empty()) {
      i = retry_.front();
      retry_.pop_front();
    } else if (next_ < requests_.size()) {
      i = next_++;
    } else {
      if (w.to >= 0) ::close(w.to);
      w.to = -1;
      w.current = -1;
      return;
    }
    w.current = static_cast<int>(i);
    w.started = Clock::now();
    // A failed write means the worker is gone; its EOF is handled by the poll loop.
    (void)send_line(w.to, requests_[i] + "\n");
  }

  // Reads what `w` wrote; ends its requests for every complete line. False at EOF or an error.
  bool read_answers(Worker& w) {
    char buf[65536];
    const ssize_t got = ::read(w.from, buf, sizeof buf);
    if (got < 0) return errno == EINTR || errno == EAGAIN;
    if (got == 0) return false;
    w.buffer.append(buf, static_cast<std::size_t>(got));
    std::size_t nl;
    while ((nl = w.buffer.find('\n')) != std::string::npos) {
      std::string line = w.buffer.substr(0, nl);
      w.buffer.erase(0, nl + 1);
      if (w.current < 0) continue;
      end(static_cast<std::size_t>(w.current), {TaskEnd::answered, std::move(line), ""});
      assign(w);
    }
    return true;
  }

  // A worker that died or ran past the time limit: reaped, its request retried or ended, and a
  // fresh worker started when work remains.
  void replace(Worker& w, bool timed_out) {
    if (timed_out) ::kill(w.pid, SIGKILL);
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    ::close(w.from);
    if (w.to >= 0) ::close(w.to);
    const int current = w.current;
    w = Worker{};
    if (current >= 0) {
      const auto i = static_cast<std::size_t>(current);
      if (timed_out) {
        end(i, {TaskEnd::timed_out, "", ""});
      } else if (++deaths_[i] < 2) {
        if (events_.retrying) events_.retrying(i, describe_exit(status));
        retry_.push_back(i);
      } else {
        end(i, {TaskEnd::died_twice, "", describe_exit(status)});
      }
    }
    if (next_ < requests_.size() || !retry_.empty()) w = start();
  }

  // One poll of every worker: answers read, deaths and time limits handled.
  void step() {
    std::vector<pollfd> fds;
    for (auto& w : workers_) fds.push_back({w.from, POLLIN, 0});
    // Wake at least every 200 ms (progress), and at the nearest time limit.
    double wait_ms = 200.0;
    for (const auto& w : workers_) {
      if (w.current < 0) continue;
      const double left = options_.timeout_s - seconds_since(w.started);
      wait_ms = std::min(wait_ms, std::max(0.0, 1000.0 * left));
    }
    const int n = ::poll(fds.data(), fds.size(), static_cast<int>(std::ceil(wait_ms)));
    if (events_.tick) events_.tick();
    if (n < 0 && errno != EINTR) {
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      Worker& w = workers_[k];
      bool dead = false;
      if (n > 0 && (fds[k].revents & (POLLIN | POLLHUP | POLLERR))) dead = !read_answers(w);
      const bool timed_out = w.current >= 0 && seconds_since(w.started) > options_.timeout_s;
      if (dead || timed_out) replace(w, timed_out);
    }
    // Workers that have finished (stdin closed, exited and reaped) are dropped.
    workers_.erase(
        std::remove_if(workers_.begin(), workers_.end(), [](const Worker& w) { return w.pid < 0; }),
        workers_.end());
  }

  const std::vector<std::string>& requests_;
  const PoolOptions& options_;
  const PoolEvents& events_;
  std::vector<Worker> workers_;
  std::deque<std::size_t> retry_;
  std::vector<int> deaths_;  // per request
  std::size_t next_ = 0, ended_ = 0;
};

}  // namespace

std::string describe_exit(int status) {
  if (WIFSIGNALED(status)) {
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "stopped";
}

std::size_t run_worker_pool(const std::vector<std::string>& requests, const PoolOptions& options,
                            const PoolEvents& events, const std::atomic<bool>& stop) {
  if (requests.empty()) return 0;
  const IgnoreSigpipe sigpipe;
  return Pool(requests, options, events).run(stop);
}

}  // namespace whirlbench::harness
