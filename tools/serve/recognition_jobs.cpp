// Recognition runs as child processes (recognition_jobs.h).
#include "serve/recognition_jobs.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cerrno>
#include <cstring>

extern char** environ;

namespace artisan::tools::serve {

namespace {

/// The recognizer's stderr lines as (stage, rough fraction done).
std::pair<std::string, double> stage_of(const std::string& line, double before) {
    struct Mark {
        const char* prefix;
        const char* stage;
        double fraction;
    };
    static const Mark kMarks[] = {
        {"library index", "reading the library index", 0.1},
        {"loading", "loading models", 0.1},
        {"processing", "processing the scan", 0.2},
        {"sub-sampling", "processing the scan", 0.25},
        {"scene detail", "processing the scan", 0.3},
        {"recognizing", "matching, grouping and verifying", 0.4},
        {"recorded as run", "recorded", 1.0},
    };
    for (const Mark& m : kMarks)
        if (line.rfind(m.prefix, 0) == 0) return {m.stage, std::max(before, m.fraction)};
    return {"", before};
}

}  // namespace

nlohmann::json JobState::to_json() const {
    return {{"id", id},        {"run_id", run_id},     {"status", status}, {"stage", stage},
            {"fraction", fraction}, {"log", log}, {"error", error},   {"seconds", seconds}};
}

RecognitionJobs::RecognitionJobs(std::filesystem::path executable,
                                 std::function<void(const JobState&)> on_failure)
    : executable_(std::move(executable)), on_failure_(std::move(on_failure)) {
    worker_ = std::thread([this] { work(); });
}

RecognitionJobs::~RecognitionJobs() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        if (child_ > 0) ::kill(child_, SIGTERM);
    }
    wake_.notify_all();
    worker_.join();
}

std::int64_t RecognitionJobs::submit(std::int64_t run_id, std::vector<std::string> args) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t id = next_id_++;
    Job job;
    job.state.id = id;
    job.state.run_id = run_id;
    job.args = std::move(args);
    jobs_[id] = std::move(job);
    queue_.push_back(id);
    wake_.notify_one();
    return id;
}

std::optional<JobState> RecognitionJobs::state(std::int64_t id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    return it->second.state;
}

void RecognitionJobs::work() {
    for (;;) {
        std::int64_t id = 0;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
            if (stopping_) return;
            id = queue_.front();
            queue_.pop_front();
        }
        try {
            run(id);
        } catch (const std::exception& e) {
            // Recording the failure failed too (the workspace busy or gone): the
            // job says so, and the server goes on.
            std::lock_guard<std::mutex> lock(mutex_);
            JobState& st = jobs_.at(id).state;
            st.status = "failed";
            st.error = std::string("recording the run failed: ") + e.what();
        }
    }
}

void RecognitionJobs::run(std::int64_t id) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> args;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        Job& job = jobs_.at(id);
        job.state.status = "running";
        job.state.stage = "starting";
        args = job.args;
    }
    auto finish = [&](const std::string& status, const std::string& error) {
        JobState s;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            JobState& st = jobs_.at(id).state;
            st.status = status;
            st.error = error;
            if (status == "done") st.fraction = 1;
            st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            s = st;
        }
        if (status == "failed" && on_failure_) on_failure_(s);
    };
    std::vector<std::string> argv_s{executable_.string()};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);

    int pipe_fd[2];
    if (::pipe2(pipe_fd, O_CLOEXEC) != 0) return finish("failed", "pipe: " + std::string(std::strerror(errno)));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);
    // The server's sockets are not close-on-exec: the child must not keep them.
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);
    // The server blocks SIGINT and SIGTERM in its threads (a thread waits for
    // them); the recognizer gets an empty mask, so that it can be stopped.
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(pipe_fd[1]);
    if (rc != 0) {
        ::close(pipe_fd[0]);
        return finish("failed", fmt::format("cannot start {}: {}", argv_s[0], std::strerror(rc)));
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        child_ = pid;
        if (stopping_) ::kill(pid, SIGTERM);
    }
    FILE* err = ::fdopen(pipe_fd[0], "r");
    if (!err) ::close(pipe_fd[0]);  // the child then ends on a broken pipe, not a full one
    char buf[4096];
    while (err && std::fgets(buf, sizeof buf, err)) {
        std::string line(buf);
        while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
        std::lock_guard<std::mutex> lock(mutex_);
        JobState& st = jobs_.at(id).state;
        const auto [stage, fraction] = stage_of(line, st.fraction);
        if (!stage.empty()) st.stage = stage;
        st.fraction = fraction;
        st.log.push_back(line);
        if (st.log.size() > 40) st.log.erase(st.log.begin());
        st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    if (err) std::fclose(err);
    int status = 0;
    pid_t waited = -1;
    do {
        waited = ::waitpid(pid, &status, 0);
    } while (waited < 0 && errno == EINTR);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        child_ = -1;
    }
    if (waited != pid)
        return finish("failed", fmt::format("cannot learn how the recognizer ended: {}",
                                            std::strerror(errno)));
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return finish("done", "");
    std::string last;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto& log = jobs_.at(id).state.log;
        last = log.empty() ? std::string() : log.back();
    }
    finish("failed", WIFSIGNALED(status)
                         ? fmt::format("the recognizer was killed by signal {}", WTERMSIG(status))
                         : fmt::format("the recognizer exited with code {}: {}",
                                       WEXITSTATUS(status), last));
}

}  // namespace artisan::tools::serve
