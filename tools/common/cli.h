#pragma once
/// \file
/// What every artisan CLI shares: exit codes and the one place errors become
/// messages.
#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <string>

namespace artisan::tools {

/// Process exit codes of every artisan tool.
enum ExitCode : int {
    kExitOk = 0,     ///< success
    kExitInput = 1,  ///< bad input: a file, a database, a value
    kExitUsage = 2,  ///< usage: unknown flag, missing argument
};

/// Runs `body` and turns exceptions into a message on stderr and an exit code:
/// CLI11 parse errors -> 2 (its help/version -> 0), artisan::Error and other
/// exceptions -> 1.
int run_guarded(const std::string& program, const std::function<int()>& body);

/// A usage error raised after parsing (e.g. two options that exclude each
/// other): exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Seconds since `t0` on the steady clock (the commands' stage timings).
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Formats a length in metres for people: "12.3 mm", "1.25 m".
std::string format_length(double metres);

}  // namespace artisan::tools
