#pragma once
// SQLite plumbing shared by the model database and the workspace (private to
// modeldb/src; the only header besides them that includes sqlite3.h): blob
// conversion, a connection, prepared statements, transactions that retry on
// SQLITE_BUSY, and opening a file of a given kind (classification by
// application_id, WAL, migrations by PRAGMA user_version).
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "artisan/core/error.h"

namespace artisan::modeldb::sqlite {

using Clock = std::chrono::steady_clock;

/// One schema migration: the script's file name and its SQL text.
struct Migration {
    std::string_view name;
    std::string_view sql;
};

/// A kind of Artisan SQLite file: what PRAGMA application_id marks it as, the
/// schema version this build writes, and the migrations to get there
/// (migration i takes user_version from i to i + 1).
struct Schema {
    std::int32_t application_id = 0;
    int version = 0;
    std::span<const Migration> migrations;
    std::string_view kind;  ///< "Artisan model database", for messages
};

// ---- little-endian blob conversion
// ----------------------------------------------------------

template <class T>
inline T byte_swapped(T value) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&value, b, sizeof(T));
    return value;
}

/// Little-endian bytes of n values: a view of the caller's array on
/// little-endian hosts, an owned converted copy otherwise. Must not outlive
/// `values`.
struct LeBytes {
    std::vector<unsigned char> owned;
    const void* data = nullptr;
    std::size_t size = 0;
};

template <class T>
inline LeBytes le_bytes(const T* values, std::size_t n) {
    LeBytes out;
    out.size = n * sizeof(T);
    if constexpr (std::endian::native == std::endian::little) {
        out.data = values;
    } else {
        out.owned.resize(out.size);
        for (std::size_t i = 0; i < n; ++i) {
            const T v = byte_swapped(values[i]);
            std::memcpy(out.owned.data() + i * sizeof(T), &v, sizeof(T));
        }
        out.data = out.owned.data();
    }
    return out;
}

/// Copies n little-endian values from `src` into `dst`.
template <class T>
inline void from_le_bytes(const void* src, std::size_t n, T* dst) {
    if (n == 0) return;
    std::memcpy(dst, src, n * sizeof(T));
    if constexpr (std::endian::native != std::endian::little)
        for (std::size_t i = 0; i < n; ++i) dst[i] = byte_swapped(dst[i]);
}

// ---- connection, statements, transactions
// ---------------------------------------------------

/// One sqlite3 connection plus the file name every error message starts with.
class Connection {
public:
    Connection() = default;
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;
    ~Connection() {
        if (db) sqlite3_close_v2(db);
    }

    /// Throws DatabaseError "FILE: context: sqlite3_errmsg".
    [[noreturn]] void fail(std::string_view context, int rc) const {
        const char* msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
        if ((rc & 0xff) == SQLITE_NOTADB)
            throw DatabaseError(fmt::format(
                "{}: is not an SQLite database ({}: {})", file, context, msg));
        throw DatabaseError(fmt::format("{}: {}: {}", file, context, msg));
    }

    /// Runs SQL without results (one or several statements).
    void exec(const std::string& sql, std::string_view context) const {
        const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
        if (rc != SQLITE_OK) fail(context, rc);
    }

    sqlite3* db = nullptr;
    std::string file;         ///< the path as given, for messages
    int busy_timeout_ms = 0;  ///< OpenOptions::busy_timeout_ms (>= 0)
};

/// A prepared statement. bind_*() take 1-based parameter indices, column_*()
/// 0-based columns.
class Statement {
public:
    Statement(const Connection& conn, std::string_view sql,
              std::string_view context)
        : conn_(conn), context_(context) {
        const int rc = sqlite3_prepare_v2(
            conn.db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr);
        if (rc != SQLITE_OK) conn.fail(context_, rc);
    }
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;
    ~Statement() { sqlite3_finalize(stmt_); }

    void bind(int i, std::int64_t v) { check(sqlite3_bind_int64(stmt_, i, v)); }
    void bind(int i, double v) { check(sqlite3_bind_double(stmt_, i, v)); }
    void bind(int i, std::string_view v) {
        check(sqlite3_bind_text64(stmt_, i, v.data(), v.size(),
                                  SQLITE_TRANSIENT, SQLITE_UTF8));
    }
    /// Binds a blob without copying: `bytes` must stay alive until the
    /// statement is done.
    void bind_blob(int i, const LeBytes& bytes) {
        if (bytes.size == 0)
            check(sqlite3_bind_zeroblob(stmt_, i,
                                        0));  // a null pointer would bind NULL
        else
            check(sqlite3_bind_blob64(stmt_, i, bytes.data, bytes.size,
                                      SQLITE_STATIC));
    }

    /// Steps once: true if a row is available, false when done. Throws on
    /// error.
    bool step() {
        const int rc = sqlite3_step(stmt_);
        if (rc == SQLITE_ROW) return true;
        if (rc == SQLITE_DONE) return false;
        conn_.fail(context_, rc);
    }
    /// Runs a statement that returns no rows.
    void run() {
        while (step()) {
        }
    }

    std::int64_t column_int64(int c) const {
        return sqlite3_column_int64(stmt_, c);
    }
    double column_double(int c) const {
        return sqlite3_column_double(stmt_, c);
    }
    bool column_is_null(int c) const {
        return sqlite3_column_type(stmt_, c) == SQLITE_NULL;
    }
    std::string column_text(int c) const {
        const auto* text =
            reinterpret_cast<const char*>(sqlite3_column_text(stmt_, c));
        const int n = sqlite3_column_bytes(stmt_, c);
        return text ? std::string(text, static_cast<std::size_t>(n))
                    : std::string();
    }
    /// Blob of column c; throws DatabaseError unless it has exactly `expected`
    /// bytes.
    const void* column_blob(int c, std::size_t expected,
                            std::string_view what) const {
        const void* data = sqlite3_column_blob(stmt_, c);
        const auto n = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c));
        if (n != expected)
            throw DatabaseError(
                fmt::format("{}: {} has {} bytes, expected {} (run check)",
                            conn_.file, what, n, expected));
        return data;
    }

    /// Blob of column c, of any length.
    std::pair<const void*, std::size_t> column_blob_any(int c) const {
        return {sqlite3_column_blob(stmt_, c),
                static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))};
    }

private:
    void check(int rc) const {
        if (rc != SQLITE_OK) conn_.fail(context_, rc);
    }

    const Connection& conn_;
    std::string context_;
    sqlite3_stmt* stmt_ = nullptr;
};

/// A transaction rolled back by the destructor unless commit() was called.
/// Write transactions are BEGIN IMMEDIATE: they take the write lock up front
/// (so they can never fail half-way with SQLITE_BUSY) and retry on SQLITE_BUSY
/// until the busy timeout has passed.
class Transaction {
public:
    enum class Kind { read, write };

    Transaction(const Connection& conn, Kind kind, std::string_view context)
        : conn_(conn), context_(context) {
        if (kind == Kind::read) {
            conn_.exec("BEGIN", context_ + " (BEGIN)");
        } else {
            retry_busy("BEGIN IMMEDIATE");
        }
        active_ = true;
    }
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    ~Transaction() {
        if (active_)
            sqlite3_exec(conn_.db, "ROLLBACK", nullptr, nullptr, nullptr);
    }

    void commit() {
        retry_busy("COMMIT");
        active_ = false;
    }

private:
    void retry_busy(const char* sql) {
        const auto deadline =
            Clock::now() + std::chrono::milliseconds(conn_.busy_timeout_ms);
        auto pause = std::chrono::milliseconds(1);
        for (;;) {
            const int rc =
                sqlite3_exec(conn_.db, sql, nullptr, nullptr, nullptr);
            if (rc == SQLITE_OK) return;
            if ((rc & 0xff) != SQLITE_BUSY || Clock::now() >= deadline)
                conn_.fail(fmt::format("{} ({})", context_, sql), rc);
            std::this_thread::sleep_for(pause);
            pause = std::min(pause * 2, std::chrono::milliseconds(50));
        }
    }

    const Connection& conn_;
    std::string context_;
    bool active_ = false;
};

// ---- opening: classification, WAL, migrations
// ----------------------------------------------

/// What the file header says about a database.
struct FileState {
    std::int64_t application_id = 0;
    std::int64_t user_version = 0;
    std::int64_t schema_objects =
        0;  ///< rows of sqlite_schema (tables, indexes, ...)
};

inline std::int64_t query_int(const Connection& conn, std::string_view sql,
                       std::string_view context) {
    Statement st(conn, sql, context);
    if (!st.step())
        throw DatabaseError(
            fmt::format("{}: {}: no result", conn.file, context));
    return st.column_int64(0);
}

/// Reads the header fields. The first read of a file that is not SQLite fails
/// here with SQLITE_NOTADB, which Connection::fail() turns into "FILE: is not
/// an SQLite database". The three values are read by one statement, so from
/// one snapshot: read one by one, another process creating the file could
/// commit between them (application_id still 0, user_version already 1),
/// and a new file would look foreign.
inline FileState read_state(const Connection& conn) {
    FileState s;
    Statement st(conn,
                 "SELECT (SELECT count(*) FROM sqlite_schema), "
                 "(SELECT application_id FROM pragma_application_id), "
                 "(SELECT user_version FROM pragma_user_version)",
                 "reading the schema and its version");
    if (!st.step())
        throw DatabaseError(conn.file +
                            ": reading the schema and its version: no result");
    s.schema_objects = st.column_int64(0);
    s.application_id = st.column_int64(1);
    s.user_version = st.column_int64(2);
    return s;
}

/// Throws unless the file is a `schema.kind` this build can use, or an empty
/// file.
inline void classify(const Connection& conn, const FileState& s, const Schema& schema) {
    if (s.application_id == schema.application_id) {
        if (s.user_version > schema.version)
            throw DatabaseError(
                fmt::format("{}: schema version {} is newer than this build "
                            "supports ({}); upgrade artisan",
                            conn.file, s.user_version, schema.version));
        if (s.user_version < 0)
            throw DatabaseError(fmt::format(
                "{}: invalid schema version {} (PRAGMA user_version)",
                conn.file, s.user_version));
        return;
    }
    if (s.application_id == 0 && s.user_version == 0 && s.schema_objects == 0)
        return;  // empty
    throw DatabaseError(
        fmt::format("{}: is an SQLite database but not an {} "
                    "(application_id {:#010x}, "
                    "expected {:#010x}; user_version {}; {} schema objects)",
                    conn.file, schema.kind, static_cast<std::uint32_t>(s.application_id),
                    static_cast<std::uint32_t>(schema.application_id), s.user_version,
                    s.schema_objects));
}

/// PRAGMA journal_mode=WAL, retried while another connection holds a lock
/// (switching needs an exclusive lock, and SQLite may return SQLITE_BUSY
/// without calling the busy handler).
inline void enable_wal(const Connection& conn) {
    const auto deadline =
        Clock::now() + std::chrono::milliseconds(conn.busy_timeout_ms);
    auto pause = std::chrono::milliseconds(1);
    for (;;) {
        sqlite3_stmt* stmt = nullptr;
        int rc = sqlite3_prepare_v2(conn.db, "PRAGMA journal_mode = WAL", -1,
                                    &stmt, nullptr);
        std::string mode;
        if (rc == SQLITE_OK) {
            rc = sqlite3_step(stmt);
            if (rc == SQLITE_ROW) {
                const auto* text =
                    reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
                mode = text ? text : "";
                rc = SQLITE_OK;
            }
        }
        if (rc != SQLITE_OK) {
            // Keep the error message: finalize() may replace it.
            const std::string msg = sqlite3_errmsg(conn.db);
            sqlite3_finalize(stmt);
            if ((rc & 0xff) == SQLITE_BUSY && Clock::now() < deadline) {
                std::this_thread::sleep_for(pause);
                pause = std::min(pause * 2, std::chrono::milliseconds(50));
                continue;
            }
            if ((rc & 0xff) == SQLITE_NOTADB)
                throw DatabaseError(
                    fmt::format("{}: is not an SQLite database (PRAGMA "
                                "journal_mode = WAL: {})",
                                conn.file, msg));
            throw DatabaseError(fmt::format("{}: PRAGMA journal_mode = WAL: {}",
                                            conn.file, msg));
        }
        sqlite3_finalize(stmt);
        if (mode != "wal")
            throw DatabaseError(
                fmt::format("{}: cannot switch to WAL journal mode (SQLite "
                            "kept '{}'); the file system may not "
                            "support shared memory",
                            conn.file, mode));
        return;
    }
}

/// Brings the schema to schema.version in one write transaction. The state is
/// read again under the write lock: another process may have created or
/// migrated the file meanwhile.
inline void migrate(const Connection& conn, const Schema& schema) {
    Transaction tx(conn, Transaction::Kind::write, "initialising the schema");
    const FileState s = read_state(conn);
    classify(conn, s, schema);
    for (auto v = s.user_version; v < schema.version; ++v) {
        const Migration& m = schema.migrations[static_cast<std::size_t>(v)];
        conn.exec(std::string(m.sql),
                  fmt::format("migration {} (schema version {} -> {})", m.name,
                              v, v + 1));
        conn.exec(fmt::format("PRAGMA user_version = {}", v + 1),
                  "setting PRAGMA user_version");
    }
    conn.exec(fmt::format("PRAGMA application_id = {}", schema.application_id),
              "setting PRAGMA application_id");
    tx.commit();
}

}  // namespace artisan::modeldb::sqlite
