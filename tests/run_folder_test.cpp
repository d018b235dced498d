// The run folder as untrusted input (src/io/run_folder.hpp): whatever is planted in a run
// folder under a name the program writes or reads, a symbolic link (to a file, a folder,
// nowhere, /dev/zero), a FIFO or a hard link to a file elsewhere, is refused with exit 2
// before anything is written, and nothing outside the folder is ever created, written,
// truncated or removed. --force replaces only the files a run writes, by name.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "io/run_folder.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::CliProcess;
using sph::testing::read_file;
using sph::testing::scene_path;

fs::path fresh_dir(const std::string& name) {
  return sph::testing::fresh_dir("run_folder", name);
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// Every entry under `dir`, links not followed: relative name -> its bytes (a file), its
/// target (a link) or a mark of its kind, with the modification time of files.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> all;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(entry.path(), dir).string();
    struct stat st {};
    ::lstat(entry.path().c_str(), &st);
    if (S_ISLNK(st.st_mode)) {
      all[name] = "link -> " + fs::read_symlink(entry.path()).string();
    } else if (S_ISREG(st.st_mode)) {
      all[name] = read_file(entry.path()) + "@" + std::to_string(st.st_mtim.tv_sec) + "." +
                  std::to_string(st.st_mtim.tv_nsec) + "#" + std::to_string(st.st_nlink);
    } else {
      all[name] = "mode " + std::to_string(st.st_mode & S_IFMT);
    }
  }
  return all;
}

/// Runs sph-render with `args` (no shell); the exit status, or -1 if it had to be killed
/// after `seconds` (a hang).
int run_for(const std::vector<std::string>& args, const fs::path& log, double seconds = 120.0) {
  CliProcess process(args, log);
  int status = -2;
  const bool ended = sph::testing::wait_for(
      [&] {
        status = process.poll();
        return status != -2;
      },
      seconds);
  if (!ended) {
    process.signal_it(SIGKILL);
    process.wait();
    return -1;
  }
  return status;
}

std::vector<std::string> small_run(const fs::path& out) {
  return {scene_path("taylor_green"),
          "--out",
          out.string(),
          "--steps",
          "4",
          "--set",
          "particles.spacing=0.05",
          "--set",
          "output.fps=400",
          "--set",
          "output.width=64",
          "--set",
          "output.height=64",
          "--vtk-every",
          "2",
          "--no-plot",
          "--quiet"};
}

// ---------------------------------------------------------------------------------------
// The checks, one file at a time.

TEST(RunFolder, PlainFileProblemNamesWhatIsPlanted) {
  const fs::path dir = fresh_dir("problems");
  fs::create_directories(dir);
  write(dir / "victim", "outside\n");
  write(dir / "plain", "mine\n");
  fs::create_symlink(dir / "victim", dir / "link");
  fs::create_hard_link(dir / "victim", dir / "hard");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  fs::create_directories(dir / "folder");
  using sph::io::plain_file_problem;
  EXPECT_EQ(plain_file_problem(dir / "plain"), "");
  EXPECT_EQ(plain_file_problem(dir / "missing"), "");
  EXPECT_NE(plain_file_problem(dir / "missing", false), "");
  EXPECT_NE(plain_file_problem(dir / "link").find("symbolic link"), std::string::npos);
  EXPECT_NE(plain_file_problem(dir / "hard").find("hard link (2 links)"), std::string::npos);
  EXPECT_NE(plain_file_problem(dir / "fifo").find("FIFO"), std::string::npos);
  EXPECT_NE(plain_file_problem(dir / "folder").find("folder"), std::string::npos);
  EXPECT_NE(plain_file_problem("/dev/null").find("device"), std::string::npos);
}

// A plain file is read whole; a link (to a file, or to /dev/zero, which never ends), a
// FIFO (which would block) and a hard link are refused at once; a file longer than the
// bound is refused before a byte of it is read.
TEST(RunFolder, ReadPlainFileRefusesWhatIsNotAPlainFileOfItsOwn) {
  const fs::path dir = fresh_dir("read");
  fs::create_directories(dir);
  write(dir / "victim", "outside\n");
  write(dir / "plain", "mine\n");
  fs::create_symlink(dir / "victim", dir / "link");
  fs::create_symlink("/dev/zero", dir / "zero");
  fs::create_hard_link(dir / "victim", dir / "hard");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  EXPECT_EQ(sph::io::read_plain_file(dir / "plain", 100), "mine\n");
  for (const char* name : {"link", "zero", "hard", "fifo"}) {
    EXPECT_THROW((void)sph::io::read_plain_file(dir / name, 1 << 20), sph::io::InputError) << name;
  }
  EXPECT_THROW((void)sph::io::read_plain_file(dir / "plain", 4), sph::io::InputError);
  EXPECT_THROW((void)sph::io::read_plain_file(dir / "missing", 4), sph::io::InputError);
}

// An atomic write over a link replaces the link by a file of its own: the file the link
// pointed to is neither written nor truncated.
TEST(RunFolder, AtomicWriteReplacesALinkAndNeverWritesThroughIt) {
  const fs::path dir = fresh_dir("atomic");
  fs::create_directories(dir);
  write(dir / "victim", "outside\n");
  fs::create_symlink(dir / "victim", dir / "run.json");
  sph::io::write_file_atomically(dir / "run.json", "new\n");
  EXPECT_EQ(read_file(dir / "victim"), "outside\n");
  EXPECT_FALSE(fs::is_symlink(dir / "run.json"));
  EXPECT_EQ(read_file(dir / "run.json"), "new\n");
}

// A subfolder is a real folder or nothing: a link to a folder elsewhere is refused.
TEST(RunFolder, SubfolderMustNotBeALink) {
  const fs::path dir = fresh_dir("subfolder");
  fs::create_directories(dir / "elsewhere");
  fs::create_symlink(dir / "elsewhere", dir / "frames");
  EXPECT_THROW(sph::io::make_run_subfolder(dir / "frames"), sph::io::InputError);
  EXPECT_NO_THROW(sph::io::make_run_subfolder(dir / "vtk"));
  EXPECT_TRUE(fs::is_directory(fs::symlink_status(dir / "vtk")));
  EXPECT_NO_THROW(sph::io::make_run_subfolder(dir / "vtk"));  // once made, accepted
}

// ---------------------------------------------------------------------------------------
// The whole program against planted folders.

/// What can be planted under a name, pointing at `outside` (a file, or a folder for the
/// names of folders): returns false where the kind does not apply.
enum class Plant { link, dangling_link, fifo, hard_link, link_to_folder };

const char* plant_name(Plant kind) {
  switch (kind) {
    case Plant::link:
      return "link";
    case Plant::dangling_link:
      return "dangling link";
    case Plant::fifo:
      return "FIFO";
    case Plant::hard_link:
      return "hard link";
    case Plant::link_to_folder:
      return "link to a folder";
  }
  return "";
}

void plant(Plant kind, const fs::path& where, const fs::path& outside) {
  fs::remove_all(where);
  fs::create_directories(where.parent_path());
  switch (kind) {
    case Plant::link:
      fs::create_symlink(outside / "victim", where);
      break;
    case Plant::dangling_link:
      fs::create_symlink(outside / "created-by-the-run", where);
      break;
    case Plant::fifo:
      ASSERT_EQ(::mkfifo(where.c_str(), 0644), 0);
      break;
    case Plant::hard_link:
      fs::create_hard_link(outside / "victim", where);
      break;
    case Plant::link_to_folder:
      fs::create_symlink(outside / "folder", where);
      break;
  }
}

void make_outside(const fs::path& outside) {
  fs::remove_all(outside);
  fs::create_directories(outside / "folder");
  write(outside / "victim", "outside: never touched\n");
  // Files under the names a run writes inside its folders, and a video.
  write(outside / "folder" / "frame_000000.png", "not a frame\n");
  write(outside / "folder" / "particles_000002.csv", "not a dump\n");
  write(outside / "folder" / "particles_000004.vtp", "not a vtp\n");
  write(outside / "folder" / "clip.mp4", "not a video\n");
}

// Every kind of link and special file, under every name the program writes or reads, in
// a folder given to --force (`resume` false) or to --resume: refused with exit 2 naming
// the entry, and nothing outside is created, written, truncated or removed.
void check_planted_entries(bool resume) {
  const fs::path base = fresh_dir(resume ? "planted_resume" : "planted_force");
  const fs::path outside = base / "outside";
  const fs::path model = base / "model";
  // A finished run with a checkpoint (taken at step 2 of 4), frames, dumps and VTK files.
  std::vector<std::string> args = small_run(model);
  args.insert(args.end(),
              {"--checkpoint-every", "1e-9", "--video", "--set", "output.video_name=clip.mp4"});
  ASSERT_EQ(run_for(args, base / "model.log"), 0) << read_file(base / "model.log");
  ASSERT_TRUE(fs::exists(model / "checkpoint.bin"));
  const std::vector<std::string> files = {"diagnostics.csv",
                                          "run.json",
                                          "diagnostics.png",
                                          "checkpoint.bin",
                                          "particles.pvd",
                                          ".sph-render.lock",
                                          "clip.mp4",
                                          "run.json.tmp",
                                          "checkpoint.bin.tmp",
                                          "diagnostics.csv.tmp-1-0",
                                          ".write-test",
                                          ".partial-x.mp4",
                                          "frames/frame_000000.png",
                                          "frames/frame_000009.png",
                                          "frames/.frame_000001.png.tmp-1-2",
                                          "particles/particles_000002.csv",
                                          "particles/particles_000004.csv.tmp",
                                          "vtk/particles_000004.vtp"};
  const std::vector<std::string> folders = {"frames", "particles", "vtk"};
  int cases = 0;
  {
    for (const auto& [names, kinds] :
         {std::pair{files,
                    std::vector{Plant::link, Plant::dangling_link, Plant::fifo, Plant::hard_link}},
          std::pair{folders, std::vector{Plant::link_to_folder, Plant::link, Plant::fifo}}}) {
      for (const std::string& name : names) {
        for (const Plant kind : kinds) {
          // A resumed run reads its checkpoint and run.json; a fresh one finds the
          // folder as --force finds it.
          make_outside(outside);
          const fs::path dir = base / "run";
          fs::remove_all(dir);
          fs::copy(model, dir, fs::copy_options::recursive);
          plant(kind, dir / name, outside);
          const auto before = snapshot(outside);  // a hard link counts 2 links from here
          std::vector<std::string> command;
          if (resume) {
            command = {"--resume", dir.string(), "--no-plot", "--quiet"};
          } else {
            command = small_run(dir);
            command.insert(command.end(),
                           {"--force", "--video", "--set", "output.video_name=clip.mp4"});
          }
          const std::string what = std::string(resume ? "--resume" : "--force") + ", " +
                                   plant_name(kind) + " as " + name;
          const fs::path log = base / "case.log";
          const int status = run_for(command, log, 60.0);
          EXPECT_EQ(status, 2) << what << ": " << read_file(log);
          EXPECT_NE(read_file(log).find(name.substr(name.rfind('/') + 1)), std::string::npos)
              << what << ": the message names the entry: " << read_file(log);
          EXPECT_TRUE(snapshot(outside) == before) << what << ": the outside changed";
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 18 * 4 + 3 * 3);
}

TEST(RunFolderProcess, PlantedEntriesAreRefusedByForceAndNothingOutsideChanges) {
  check_planted_entries(false);
}

TEST(RunFolderProcess, PlantedEntriesAreRefusedByResumeAndNothingOutsideChanges) {
  check_planted_entries(true);
}

// --force removes the files a run writes, by name, and nothing else: a user's notes, a
// video of another name and a file of their own inside frames/ stay.
TEST(RunFolderProcess, ForceReplacesOnlyTheFilesARunWrites) {
  const fs::path base = fresh_dir("force");
  const fs::path dir = base / "run";
  ASSERT_EQ(run_for(small_run(dir), base / "first.log"), 0) << read_file(base / "first.log");
  write(dir / "notes.txt", "mine\n");
  write(dir / "talk.mp4", "my video\n");
  write(dir / "frames" / "notes.txt", "mine too\n");
  write(dir / "frames" / "frame_000099.png", "a stale frame\n");
  std::vector<std::string> args = small_run(dir);
  args.push_back("--force");
  ASSERT_EQ(run_for(args, base / "second.log"), 0) << read_file(base / "second.log");
  EXPECT_EQ(read_file(dir / "notes.txt"), "mine\n");
  EXPECT_EQ(read_file(dir / "talk.mp4"), "my video\n");
  EXPECT_EQ(read_file(dir / "frames" / "notes.txt"), "mine too\n");
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_000099.png")) << "a frame of the old run";
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000000.png"));
}

// A checkpoint that is a FIFO (which would block the read forever) or a link to /dev/zero
// (which would never end it) is refused at once, exit 2.
TEST(RunFolderProcess, CheckpointThatIsAFifoOrDeviceIsRefusedAtOnce) {
  const fs::path base = fresh_dir("fifo");
  const fs::path model = base / "model";
  std::vector<std::string> args = small_run(model);
  args.insert(args.end(), {"--checkpoint-every", "1e-9"});
  ASSERT_EQ(run_for(args, base / "model.log"), 0) << read_file(base / "model.log");
  for (const bool fifo : {true, false}) {
    const fs::path dir = base / (fifo ? "as_fifo" : "as_zero");
    fs::remove_all(dir);
    fs::copy(model, dir, fs::copy_options::recursive);
    fs::remove(dir / "checkpoint.bin");
    if (fifo) {
      ASSERT_EQ(::mkfifo((dir / "checkpoint.bin").c_str(), 0644), 0);
    } else {
      fs::create_symlink("/dev/zero", dir / "checkpoint.bin");
    }
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(
        run_for({"--resume", dir.string(), "--no-plot", "--quiet"}, base / "resume.log", 30.0), 2)
        << read_file(base / "resume.log");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              30.0);
  }
}

// A checkpoint longer than the memory left could decode (a sparse file of 64 GiB; the
// machines this runs on have at most 24 GiB) is refused before it is read, exit 2.
TEST(RunFolderProcess, CheckpointLargerThanTheMemoryIsRefusedBeforeItIsRead) {
  const fs::path base = fresh_dir("huge");
  const fs::path dir = base / "run";
  std::vector<std::string> args = small_run(dir);
  args.insert(args.end(), {"--checkpoint-every", "1e-9"});
  ASSERT_EQ(run_for(args, base / "model.log"), 0) << read_file(base / "model.log");
  fs::resize_file(dir / "checkpoint.bin", std::uintmax_t{64} << 30);
  const int status =
      run_for({"--resume", dir.string(), "--no-plot", "--quiet"}, base / "resume.log", 60.0);
  EXPECT_EQ(status, 2) << read_file(base / "resume.log");
  EXPECT_NE(read_file(base / "resume.log").find("bytes, more than the"), std::string::npos)
      << read_file(base / "resume.log");
}

// A run's CSV with a tail of 64 GiB (sparse) after its rows: --resume reads no more than
// the checkpoint's rows can take, cuts the tail and goes on (it read the whole file).
TEST(RunFolderProcess, CsvWithAHugeTailIsCutNotRead) {
  const fs::path base = fresh_dir("csv_tail");
  const fs::path dir = base / "run";
  std::vector<std::string> args = small_run(dir);
  args.insert(args.end(), {"--checkpoint-every", "1e-9", "--no-render"});
  ASSERT_EQ(run_for(args, base / "model.log"), 0) << read_file(base / "model.log");
  const std::string rows = read_file(dir / "diagnostics.csv");
  fs::resize_file(dir / "diagnostics.csv", std::uintmax_t{64} << 30);
  EXPECT_EQ(run_for({"--resume", dir.string(), "--no-plot", "--quiet"}, base / "resume.log", 60.0),
            0)
      << read_file(base / "resume.log");
  EXPECT_EQ(read_file(dir / "diagnostics.csv"), rows);
}

}  // namespace
