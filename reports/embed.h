// TEAMTUNE_EMBED(name, path): the file at `path` placed into .rodata by the assembler's
// .incbin (GNU as, as used by GCC and Clang on Linux), and `asset_name()` returning it: no
// generated megabyte-long C++ arrays to compile. Each file gets a begin and an end symbol;
// the including .cpp lists its files in OBJECT_DEPENDS (CMake), so it is rebuilt when one
// of them changes. For .cpp files only (it defines symbols).
#pragma once

#include <cstddef>
#include <string_view>

#define TEAMTUNE_EMBED(name, path)                                  \
  asm(".section .rodata\n"                                          \
      ".balign 16\n"                                                \
      ".hidden teamtune_asset_" #name "_begin\n"                    \
      ".hidden teamtune_asset_" #name "_end\n"                      \
      ".globl teamtune_asset_" #name "_begin\n"                     \
      ".globl teamtune_asset_" #name "_end\n"                       \
      "teamtune_asset_" #name "_begin:\n"                           \
      ".incbin \"" path "\"\n"                                      \
      "teamtune_asset_" #name "_end:\n"                             \
      ".previous\n");                                               \
  extern "C" const char teamtune_asset_##name##_begin[];            \
  extern "C" const char teamtune_asset_##name##_end[];              \
  namespace {                                                       \
  std::string_view asset_##name() {                                 \
    return {teamtune_asset_##name##_begin,                          \
            static_cast<std::size_t>(teamtune_asset_##name##_end -  \
                                     teamtune_asset_##name##_begin)}; \
  }                                                                 \
  }
