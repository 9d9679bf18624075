// The schema of the trial database and its migrations (docs/SCHEMA.md).
//
// Internal to db/: it names SQLiteCpp types, which nothing outside db/ may see.
#pragma once

#include <SQLiteCpp/Database.h>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace teamtune::db::detail {

// PRAGMA application_id of every teamtune database: the bytes 't' 'T' 'u' 'n'. Other
// applications' SQLite files carry 0 or their own id; we refuse both kinds.
inline constexpr std::uint32_t kApplicationId = 0x7454756E;

// migrations()[v - 1] takes a database from user_version v - 1 to v. Version 0 is a
// blank database. Released migrations are never edited: a change is a new entry.
const std::vector<std::string_view>& migrations();

// The newest schema this build reads and writes (PRAGMA user_version).
int schema_version();

// Brings a checked, writable database up to schema_version(), all pending steps in one
// IMMEDIATE transaction together with application_id and user_version, so a kill at any
// moment leaves either the old or the new schema. `file` is for messages.
void migrate(SQLite::Database& database, const std::filesystem::path& file);

}  // namespace teamtune::db::detail
