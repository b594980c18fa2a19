#pragma once
/// \file
/// The exceptions artisan throws. Every message names the file or the field
/// that was wrong, so the user can fix the input without reading the source.
#include <stdexcept>
#include <string>

namespace artisan {

/// Common base of every artisan exception: catch `const artisan::Error&` once
/// in `main`.
class Error {
public:
    virtual ~Error() = default;
    /// The message (same text as std::exception::what()).
    virtual const char* what() const noexcept = 0;
    /// Process exit code a tool should return for this error (1 = bad input).
    virtual int exit_code() const noexcept { return 1; }
};

/// A bad argument or parameter value (e.g. a negative bin size).
class InputError : public std::invalid_argument, public Error {
public:
    explicit InputError(const std::string& msg) : std::invalid_argument(msg) {}
    const char* what() const noexcept override {
        return std::invalid_argument::what();
    }
};

/// A file that cannot be read or written, or whose contents are malformed.
class FormatError : public std::runtime_error, public Error {
public:
    explicit FormatError(const std::string& msg) : std::runtime_error(msg) {}
    const char* what() const noexcept override {
        return std::runtime_error::what();
    }
};

/// A model database that cannot be opened, is not an artisan database, is
/// corrupt or busy.
class DatabaseError : public std::runtime_error, public Error {
public:
    explicit DatabaseError(const std::string& msg) : std::runtime_error(msg) {}
    const char* what() const noexcept override {
        return std::runtime_error::what();
    }
};

/// A numerical failure (degenerate geometry, a solver that did not converge).
class NumericalError : public std::runtime_error, public Error {
public:
    explicit NumericalError(const std::string& msg) : std::runtime_error(msg) {}
    const char* what() const noexcept override {
        return std::runtime_error::what();
    }
};

}  // namespace artisan
