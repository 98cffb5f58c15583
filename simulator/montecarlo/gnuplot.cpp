#include "gnuplot.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace fdi::mc {

std::string gnuplot_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {  // the message names the byte: the string itself would break the line
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", u);
      throw std::invalid_argument("gnuplot cannot take a control character (byte " + std::string(hex) + ") in a name");
    }
    q += c;
    if (c == '\'') q += '\'';
  }
  return q + "'";
}

std::string gnuplot_output(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("empty plot file name");
  return gnuplot_quote(std::filesystem::absolute(path).string());
}

std::string gnuplot_output_problem(const std::string& path) {
  try {
    gnuplot_output(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

namespace {

/// The script in a file of our own (mkstemp: no name to guess), removed on scope exit.
class ScriptFile {
 public:
  explicit ScriptFile(const std::string& text) {
    path_ = (std::filesystem::temp_directory_path() / "fdi-plot-XXXXXX.gp").string();
    std::vector<char> name(path_.begin(), path_.end());
    name.push_back('\0');
    const int fd = ::mkstemps(name.data(), 3);
    if (fd < 0) throw std::runtime_error("cannot create a gnuplot script in " + path_ + ": " + std::strerror(errno));
    path_ = name.data();
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        ::close(fd);
        ::unlink(path_.c_str());
        throw std::runtime_error("cannot write " + path_);
      }
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~ScriptFile() { ::unlink(path_.c_str()); }
  ScriptFile(const ScriptFile&) = delete;
  ScriptFile& operator=(const ScriptFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

void run_gnuplot(const std::string& script, const std::string& what) {
  const ScriptFile file(script);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  std::string prog = "gnuplot";
  std::string arg = file.path();
  char* argv[] = {prog.data(), arg.data(), nullptr};
  pid_t pid = -1;
  const int err = ::posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0)
    throw std::runtime_error("cannot start gnuplot (" + std::string(std::strerror(err)) + ") to write " + what +
                             "; is the gnuplot-nox package installed?");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waiting for gnuplot: " + std::string(std::strerror(errno)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("gnuplot failed (" +
                             (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                                : "signal " + std::to_string(WTERMSIG(status))) +
                             ") while writing " + what);
}

}  // namespace fdi::mc
