#pragma once
// "[=====>     ] 12/96 label", redrawn in place on a terminal (valo bench, valo suite).
#include <algorithm>
#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace valo::app {

inline void progressBar(std::size_t done, std::size_t total, const std::string& label) {
  constexpr int kWidth = 30;
  const int filled = int(kWidth * done / std::max<std::size_t>(total, 1));
  fmt::print("\r\033[K  [{:=<{}}{}{:<{}}] {}/{} {}", "", filled, done < total ? ">" : "=", "", kWidth - filled - 1,
             done, total, label.substr(0, 60));
  if (done == total) fmt::print("\n");
  std::fflush(stdout);
}

}  // namespace valo::app
