#pragma once
/// @file user_cache.hpp
/// @brief The user's private cache directory of ClickGo ($XDG_CACHE_HOME/clickgo or
/// ~/.cache/clickgo), made 0700 and checked before anything in it is trusted.

#include <string>

namespace clickgo::core {

/// @brief Where the cache is and, when it may not be used, why.
struct UserCacheDir {
  std::string path;  ///< $XDG_CACHE_HOME/clickgo (when absolute) or $HOME/.cache/clickgo
  bool usable =
      false;  ///< created or found, a real directory, owned by us, not group/world-writable
  std::string refusal;  ///< why it is not usable (empty when usable)
};

/// @brief Finds (and creates, mode 0700, with its parents) the ClickGo cache directory.
///
/// It is usable only if it is a directory (not a symbolic link), owned by the effective user,
/// without group or world write permission, and its parent is not writable by others (unless
/// sticky): another local user could otherwise plant or change what the cache holds (a
/// precomputed navigation grid is read back without any other check). A relative
/// $XDG_CACHE_HOME is ignored, as the XDG base directory specification says. Never throws.
UserCacheDir userCacheDir();

}  // namespace clickgo::core
