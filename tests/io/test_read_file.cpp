// read_text_file: the one rule every whole-file reader meets.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "roughride/error.hpp"
#include "roughride/io/read_file.hpp"

namespace roughride {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("roughride_read_file_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string written(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string error_of(const std::string& path, const TextFileRule& rule = {}) {
  try {
    read_text_file(path, rule);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadTextFile, ReadsARegularFileWhole) {
  const std::string text = std::string("a,b\r\n1,2\n") + std::string(200000, 'x');
  EXPECT_EQ(read_text_file(written("whole.csv", text)), text);
}

TEST(ReadTextFile, RefusesDevicesFoldersAndMissingFilesNamingThem) {
  EXPECT_NE(error_of("/dev/zero").find("/dev/zero: the file is a device"), std::string::npos);
  EXPECT_NE(error_of(std::filesystem::temp_directory_path().string()).find("is a folder"), std::string::npos);
  TextFileRule rule;
  rule.field = "--drive";
  rule.what = "drive history";
  const std::string missing = error_of(temp_path("no-such-file"), rule);
  EXPECT_NE(missing.find("cannot open the drive history"), std::string::npos) << missing;
  EXPECT_NE(missing.find("--drive"), std::string::npos) << missing;
}

TEST(ReadTextFile, ARegularFileLargerThanTheLimitIsRefusedBeforeItIsRead) {
  TextFileRule rule;
  rule.max_bytes = 1000;
  const std::string path = written("big.csv", std::string(1001, '1'));
  EXPECT_NE(error_of(path, rule).find("more than the 1000 bytes"), std::string::npos);
  EXPECT_EQ(read_text_file(written("fits.csv", std::string(1000, '1')), rule).size(), 1000u);
}

TEST(ReadTextFile, AStreamIsReadUpToTheLimitAndNoFurther) {
  const std::string fifo = temp_path("fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A writer that would go on for 64 MB: the reader stops at its limit (the
  // writer then sees a closed pipe: EPIPE, not the signal).
  const auto previous = std::signal(SIGPIPE, SIG_IGN);
  std::thread writer([&] {
    std::FILE* f = std::fopen(fifo.c_str(), "wb");
    if (!f) return;
    const std::string block(1 << 16, 'z');
    for (int i = 0; i < 1024; ++i)
      if (std::fwrite(block.data(), 1, block.size(), f) != block.size()) break;  // the reader closed it
    std::fclose(f);
  });
  TextFileRule rule;
  rule.max_bytes = 1 << 20;
  const std::string message = error_of(fifo, rule);
  writer.join();
  std::signal(SIGPIPE, previous);
  std::filesystem::remove(fifo);
  EXPECT_NE(message.find("goes on past 1 MiB"), std::string::npos) << message;
}

TEST(ReadTextFile, TextOnlyRefusesAControlCharacterNamingItsLine) {
  TextFileRule rule;
  rule.text_only = true;
  rule.what = "model file";
  const std::string path = written("nul.yaml", std::string("name: x\r\nbodies:\n\tb: {mass: 25") + '\0' + "0}\n");
  const std::string message = error_of(path, rule);
  EXPECT_NE(message.find(path + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("0x00"), std::string::npos) << message;
  rule.text_only = false;
  EXPECT_EQ(read_text_file(path, rule).size(), std::filesystem::file_size(path));
}

}  // namespace
}  // namespace roughride
