#include "smf/io/atomic_file.hpp"

#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "support/temp_dir.hpp"

namespace {
std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("write_file_atomic: the file appears whole; a failing writer leaves the old one and no temporary") {
  smf::test::TempDir dir("atomic_file", true);
  const auto path = dir.path / "out.txt";
  smf::write_file_atomic(path.string(), [](std::ostream& o) { o << "first"; });
  CHECK(read_all(path) == "first");
  CHECK_FALSE(smf::test::has_temporary(path));
  CHECK_THROWS_WITH_AS(smf::write_file_atomic(path.string(),
                                              [](std::ostream& o) {
                                                o << "half of the sec";
                                                throw std::runtime_error("writer gave up");
                                              }),
                       "writer gave up", std::runtime_error);
  CHECK(read_all(path) == "first");
  CHECK_FALSE(smf::test::has_temporary(path));
  CHECK_THROWS_WITH_AS(smf::write_file_atomic((dir.path / "no" / "such" / "dir.txt").string(), [](std::ostream&) {}),
                       doctest::Contains("dir.txt: cannot open the temporary file"), std::runtime_error);
}

TEST_CASE("AtomicFile: nothing under the final name before commit; destroyed uncommitted, the temporary goes") {
  smf::test::TempDir dir("atomic_stream", true);
  const auto path = dir.path / "frames.bin";
  {
    smf::AtomicFile f(path.string());
    f.stream() << "frame 0 ";
    CHECK_FALSE(std::filesystem::exists(path));
    CHECK(smf::test::has_temporary(path));
    f.stream() << "frame 1";
    f.commit();
    CHECK(f.committed());
    CHECK_THROWS_AS(f.commit(), std::logic_error);
  }
  CHECK(read_all(path) == "frame 0 frame 1");
  {
    smf::AtomicFile unfinished(path.string());
    unfinished.stream() << "never";
  }
  CHECK(read_all(path) == "frame 0 frame 1");
  CHECK_FALSE(smf::test::has_temporary(path));
}

TEST_CASE("a writer killed (SIGKILL) at any of 20 moments leaves the old file or the new one, whole") {
  smf::test::TempDir dir("atomic_kill", true);
  const auto path = dir.path / "big.bin";
  const size_t n = size_t(4) << 20;  // 4 MB per generation: a write takes milliseconds
  auto generation = [&](char g) { return std::string(n, g); };
  smf::write_file_atomic(path.string(), [&](std::ostream& o) { o << generation('a'); });
  int replaced = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // rewrite it, streamed in 64 KB pieces, until killed
      try {
        for (int g = 1;; ++g) {
          smf::AtomicFile f(path.string());
          const std::string piece(64 << 10, char('a' + g % 26));
          for (size_t w = 0; w < n; w += piece.size()) f.stream() << piece;
          f.commit();
        }
      } catch (...) {
        ::_exit(3);
      }
    }
    ::usleep(useconds_t(trial * trial * 500));  // 0 to 180 ms
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    const std::string got = read_all(path);
    REQUIRE(got.size() == n);
    CHECK(got == generation(got[0]));  // one generation throughout
    replaced += got[0] != 'a';
    std::filesystem::remove(path.string() + ".tmp." + std::to_string(child));  // what the killed writer left
  }
  CHECK(replaced > 0);  // some kills came after a rename
  CHECK_FALSE(smf::test::has_temporary(path));
}
