#include "common/cli.h"

#include <cmath>
#include <fmt/format.h>
#include <iostream>

#include "artisan/core/error.h"

namespace artisan::tools {

int run_guarded(const std::string& program, const std::function<int()>& body) {
    try {
        return body();
    } catch (const CLI::CallForHelp& e) {
        return 0;
    } catch (const CLI::ParseError& e) {
        // Help and version requests are ParseErrors with exit code 0.
        if (e.get_exit_code() == 0) return 0;
        std::cerr << program << ": " << e.what()
                  << "\n(run with --help for usage)\n";
        return kExitUsage;
    } catch (const UsageError& e) {
        std::cerr << program << ": " << e.what()
                  << "\n(run with --help for usage)\n";
        return kExitUsage;
    } catch (const artisan::Error& e) {
        std::cerr << program << ": error: " << e.what() << "\n";
        return e.exit_code();
    } catch (const std::bad_alloc&) {
        std::cerr << program << ": error: out of memory\n";
        return kExitInput;
    } catch (const std::exception& e) {
        std::cerr << program << ": error: " << e.what() << "\n";
        return kExitInput;
    }
}

std::string format_length(double m) {
    const double a = std::abs(m);
    if (a >= 1.0) return fmt::format("{:.3f} m", m);
    if (a >= 1e-3) return fmt::format("{:.2f} mm", m * 1e3);
    return fmt::format("{:.1f} um", m * 1e6);
}

}  // namespace artisan::tools
