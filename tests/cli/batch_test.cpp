// --batch's job lines (cli/batch.h) and the sequence writer thread (cli/frame_writer.h).
#include <doctest/doctest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "cli/batch.h"
#include "cli/frame_writer.h"
#include "core/error.h"

using pbgi::cli::split_job_line;

TEST_CASE("Batch: a job line splits at blanks, quotes keep spaces inside one argument") {
  CHECK(split_job_line("") == std::vector<std::string>{});
  CHECK(split_job_line("  -o a.png\t--width 8 \r") == std::vector<std::string>{"-o", "a.png", "--width", "8"});
  CHECK(split_job_line("'my scene.glb' -o \"out put.png\"") == std::vector<std::string>{"my scene.glb", "-o", "out put.png"});
  CHECK(split_job_line("-o ''") == std::vector<std::string>{"-o", ""});
  CHECK(split_job_line("a\"b c\"d") == std::vector<std::string>{"ab cd"});
  CHECK_THROWS_WITH_AS(split_job_line("-o 'open"), "unterminated ' quote", pbgi::InputError);
}

TEST_CASE("Batch: the file's jobs keep their line numbers, comments and blank lines are skipped") {
  const auto path = std::filesystem::path(PBGI_BINARY_DIR) / "batch_test_jobs.txt";
  std::ofstream(path) << "# a comment\n-o a.png\n\n   # indented comment\n-o \"b.png\n--width 4\n";
  const auto jobs = pbgi::cli::read_batch_file(path.string());
  REQUIRE(jobs.size() == 3);
  CHECK(jobs[0].line == 2);
  CHECK(jobs[0].args == std::vector<std::string>{"-o", "a.png"});
  CHECK(jobs[1].line == 5);
  CHECK(jobs[1].error == "unterminated \" quote");
  CHECK(jobs[2].line == 6);
  CHECK_THROWS_WITH_AS(pbgi::cli::read_batch_file("/nonexistent/jobs.txt"),
                       doctest::Contains("/nonexistent/jobs.txt: cannot read the batch file"), pbgi::InputError);
}

TEST_CASE("FrameWriter: jobs run in order, never more than the capacity held at once") {
  std::vector<int> order;
  std::atomic<int> submitted{0}, finished{0};
  int most_held = 0;
  {
    pbgi::cli::FrameWriter writer(2);
    for (int i = 0; i < 20; ++i) {
      writer.submit([&, i] {
        most_held = std::max(most_held, submitted.load() - finished.load());
        order.push_back(i);
        ++finished;
      });
      ++submitted;
    }
    writer.finish();
  }
  CHECK(order.size() == 20);
  for (int i = 0; i < 20; ++i) CHECK(order[i] == i);
  CHECK(most_held <= 2);
}

TEST_CASE("FrameWriter: the first job error is rethrown and the jobs after it are dropped") {
  pbgi::cli::FrameWriter writer(1);
  int ran = 0;
  writer.submit([&] { ++ran; });
  writer.submit([&] { throw pbgi::InputError("f_0001.png: cannot write image"); });
  bool thrown = false;
  try {
    for (int i = 0; i < 5; ++i) writer.submit([&] { ++ran; });
    writer.finish();
  } catch (const pbgi::InputError& e) {
    thrown = true;
    CHECK(std::string(e.what()) == "f_0001.png: cannot write image");
  }
  CHECK(thrown);
  CHECK_THROWS_AS(writer.finish(), pbgi::InputError);
  CHECK(ran == 1);
}

TEST_CASE("FrameWriter: destroyed before finish(), it still runs what was queued") {
  int ran = 0;
  {
    pbgi::cli::FrameWriter writer(3);
    for (int i = 0; i < 3; ++i) writer.submit([&] { ++ran; });
  }
  CHECK(ran == 3);
}
