#pragma once
/// \file
/// Recognition runs started from the page: a queue worked by one thread, each
/// run an `artisan recognize ... --workspace W --workspace-run N` process
/// (so a run's memory and a crash stay out of the server, and the server
/// answers while it runs). Its stderr lines are the job's progress.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <sys/types.h>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace artisan::tools::serve {

/// A job as the page polls it.
struct JobState {
    std::int64_t id = 0;
    std::int64_t run_id = 0;  ///< the workspace run it completes
    std::string status = "queued";  ///< "queued", "running", "done", "failed"
    std::string stage = "queued";   ///< the recognizer's current step
    double fraction = 0;            ///< rough progress, 0..1
    std::vector<std::string> log;   ///< the process's last stderr lines
    std::string error;              ///< why it failed
    double seconds = 0;             ///< run time so far
    nlohmann::json to_json() const;
};

class RecognitionJobs {
public:
    /// `on_failure(job)` is called on the worker thread when a run fails (to
    /// record it in the workspace).
    RecognitionJobs(std::filesystem::path executable,
                    std::function<void(const JobState&)> on_failure);
    /// Stops the worker; a running process is killed.
    ~RecognitionJobs();
    RecognitionJobs(const RecognitionJobs&) = delete;
    RecognitionJobs& operator=(const RecognitionJobs&) = delete;

    /// Queues `artisan <args>` for `run_id`; returns the job id.
    std::int64_t submit(std::int64_t run_id, std::vector<std::string> args);
    std::optional<JobState> state(std::int64_t id) const;

private:
    struct Job {
        JobState state;
        std::vector<std::string> args;
    };
    void work();
    void run(std::int64_t id);

    std::filesystem::path executable_;
    std::function<void(const JobState&)> on_failure_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::map<std::int64_t, Job> jobs_;
    std::deque<std::int64_t> queue_;
    std::int64_t next_id_ = 1;
    bool stopping_ = false;
    pid_t child_ = -1;
    std::thread worker_;
};

}  // namespace artisan::tools::serve
