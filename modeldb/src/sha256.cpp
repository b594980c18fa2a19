// sha256_file(): SHA-256 of a file's bytes through OpenSSL's EVP interface.
#include <openssl/err.h>
#include <openssl/evp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "artisan/core/error.h"
#include "artisan/modeldb/model_database.h"

namespace artisan::modeldb {
namespace {

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
struct MdCtxFree {
    void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};

[[noreturn]] void openssl_failure(const std::filesystem::path& path,
                                  const char* call) {
    const unsigned long code = ERR_get_error();
    char buf[256] = "unknown error";
    if (code != 0) ERR_error_string_n(code, buf, sizeof buf);
    throw FormatError(fmt::format("{}: cannot compute SHA-256: {} failed ({})",
                                  path.string(), call, buf));
}

}  // namespace

std::string sha256_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw FormatError(path.string() +
                          ": cannot compute SHA-256: is a directory");
    errno = 0;
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file)
        throw FormatError(fmt::format("{}: cannot open for reading: {}",
                                      path.string(), std::strerror(errno)));

    std::unique_ptr<EVP_MD_CTX, MdCtxFree> ctx(EVP_MD_CTX_new());
    if (!ctx) openssl_failure(path, "EVP_MD_CTX_new");
    if (EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
        openssl_failure(path, "EVP_DigestInit_ex");

    std::vector<unsigned char> buffer(1 << 16);
    for (;;) {
        const std::size_t n =
            std::fread(buffer.data(), 1, buffer.size(), file.get());
        if (n > 0 && EVP_DigestUpdate(ctx.get(), buffer.data(), n) != 1)
            openssl_failure(path, "EVP_DigestUpdate");
        if (n < buffer.size()) {
            if (std::ferror(file.get()))
                throw FormatError(fmt::format(
                    "{}: read error: {}", path.string(), std::strerror(errno)));
            break;  // end of file
        }
    }

    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(ctx.get(), digest, &length) != 1)
        openssl_failure(path, "EVP_DigestFinal_ex");

    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex;
    hex.reserve(2 * length);
    for (unsigned int i = 0; i < length; ++i) {
        hex.push_back(kHex[digest[i] >> 4]);
        hex.push_back(kHex[digest[i] & 0xf]);
    }
    return hex;
}

}  // namespace artisan::modeldb
