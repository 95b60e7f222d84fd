#include "clickgo/core/user_cache.hpp"

#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace clickgo::core {
namespace {

std::string homeDir() {
  if (const char* home = std::getenv("HOME"); home != nullptr && home[0] == '/') {
    return home;
  }
  std::vector<char> buf(16384);
  struct passwd pw {};
  struct passwd* found = nullptr;
  if (::getpwuid_r(::geteuid(), &pw, buf.data(), buf.size(), &found) == 0 && found != nullptr &&
      found->pw_dir != nullptr && found->pw_dir[0] == '/') {
    return found->pw_dir;
  }
  return {};
}

/// mkdir -p with mode 0700 for the directories it creates (existing ones are left alone).
bool makeDirs(const std::string& path, std::string* why) {
  std::string partial;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    partial = path.substr(0, pos);
    if (partial.empty()) {
      continue;
    }
    if (::mkdir(partial.c_str(), 0700) != 0 && errno != EEXIST) {
      *why = "cannot create " + partial + ": " + std::strerror(errno);
      return false;
    }
  }
  return true;
}

std::string octal(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%03o", static_cast<unsigned>(mode & 0777));
  return buf;
}

}  // namespace

UserCacheDir userCacheDir() {
  UserCacheDir out;
  std::string base;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && xdg[0] == '/') {
    base = xdg;
  } else {
    const std::string home = homeDir();
    if (home.empty()) {
      out.refusal = "no home directory ($HOME unset) and no absolute $XDG_CACHE_HOME";
      return out;
    }
    base = home + "/.cache";
  }
  while (base.size() > 1 && base.back() == '/') {
    base.pop_back();
  }
  out.path = base + "/clickgo";
  if (!makeDirs(out.path, &out.refusal)) {
    return out;
  }
  struct stat st {};
  if (::lstat(out.path.c_str(), &st) != 0) {
    out.refusal = "cannot inspect " + out.path + ": " + std::strerror(errno);
    return out;
  }
  if (S_ISLNK(st.st_mode)) {
    out.refusal = out.path + " is a symbolic link, not a directory of ours";
    return out;
  }
  if (!S_ISDIR(st.st_mode)) {
    out.refusal = out.path + " is not a directory";
    return out;
  }
  if (st.st_uid != ::geteuid()) {
    out.refusal = out.path + " is owned by uid " + std::to_string(st.st_uid) + ", not by us (uid " +
                  std::to_string(::geteuid()) + ")";
    return out;
  }
  if ((st.st_mode & (S_IWGRP | S_IWOTH)) != 0) {
    out.refusal = out.path + " is writable by others (mode " + octal(st.st_mode) + ")";
    return out;
  }
  struct stat parent {};
  if (::stat(base.c_str(), &parent) == 0 && (parent.st_mode & (S_IWGRP | S_IWOTH)) != 0 &&
      (parent.st_mode & S_ISVTX) == 0) {
    out.refusal = base + " is writable by others without the sticky bit (mode " +
                  octal(parent.st_mode) + "): " + out.path + " could be replaced";
    return out;
  }
  out.usable = true;
  return out;
}

}  // namespace clickgo::core
