#pragma once
// A resumable run directory: the files a long run leaves, kept consistent with its checkpoint
// so that a run stopped at any moment (pause, Ctrl-C, crash, sentinel) continues
// bit-identically. The checkpoint holds the simulation state, the states of the observers
// that accumulate (averages, counters), and the length of every append-only output at that
// step; resuming cuts each output back to that length and appends from there, so no line is
// written twice and none is lost. Small files (configuration, summaries) are written
// atomically (temporary file, then rename).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <granular/io/checkpoint.hpp>

namespace granular {

class run_directory {
public:
  explicit run_directory(std::filesystem::path dir) : dir_(std::move(dir)) {}
  run_directory(const run_directory&) = delete;
  run_directory& operator=(const run_directory&) = delete;
  ~run_directory() { close(); }

  const std::filesystem::path& path() const { return dir_; }
  std::filesystem::path file(const std::string& name) const { return dir_ / name; }
  /// A run lives here when its configuration does (the program names the file).
  bool holds(const std::string& config_name) const { return std::filesystem::exists(file(config_name)); }

  /// Writes `text` to `name` atomically: readers see the old file or the new one, never a torn one.
  void write_atomic(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = file(name), tmp = p.string() + ".tmp";
    {
      std::ofstream f(tmp);
      f << text;
      if (!(f << std::flush)) throw std::runtime_error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, p);
  }

  /// A new run: creates the directory, removes the files of an earlier run and opens the
  /// append-only outputs empty.
  void start(const std::vector<std::string>& outputs, const std::vector<std::string>& stale) {
    std::filesystem::create_directories(dir_);
    for (const auto& f : stale) std::filesystem::remove(file(f));
    open(outputs, "w");
  }

  /// Continues a run: reads the checkpoint into `states` (each has load(archive), in the
  /// order checkpoint() saved them), then opens the outputs cut back to their checkpointed length.
  template <class... States>
  void resume(const std::vector<std::string>& outputs, States&... states) {
    reopen_outputs(outputs, load(outputs, states...));
  }

  /// Reads the checkpoint into `states`; returns the outputs' lengths it records (one per
  /// output: a checkpoint of another program's layout is refused). Opens nothing, so a caller
  /// that refuses the resume after looking at the state leaves the directory as it was.
  template <class... States>
  std::vector<std::int64_t> load(const std::vector<std::string>& outputs, States&... states) {
    checkpoint_reader r(file(checkpoint_name).string());
    (states.load(r), ...);
    std::vector<std::int64_t> sizes;
    r.get(sizes);
    if (sizes.size() != outputs.size())
      throw checkpoint_error("checkpoint '" + file(checkpoint_name).string() + "' records " +
                             std::to_string(sizes.size()) + " outputs, the run has " + std::to_string(outputs.size()));
    return sizes;
  }

  /// Opens the outputs cut back to the lengths a checkpoint recorded. An output shorter than
  /// its recorded length is not this run's (cutting "back" would pad it with zeros): refused.
  void reopen_outputs(const std::vector<std::string>& outputs, const std::vector<std::int64_t>& sizes) {
    for (std::size_t k = 0; k < outputs.size(); ++k) {
      const auto have = std::filesystem::file_size(file(outputs[k]));
      if (have < static_cast<std::uintmax_t>(sizes[k]))
        throw checkpoint_error(file(outputs[k]).string() + " holds " + std::to_string(have) + " bytes, fewer than the " +
                               std::to_string(sizes[k]) + " its checkpoint records: it is not the output of this checkpoint's run");
    }
    for (std::size_t k = 0; k < outputs.size(); ++k)
      std::filesystem::resize_file(file(outputs[k]), static_cast<std::uintmax_t>(sizes[k]));
    open(outputs, "a");
  }

  /// Opens the outputs empty, for a run continued from its checkpoint alone (moved to another
  /// machine, the outputs so far archived or analysed elsewhere); the caller writes a checkpoint
  /// at once, so that the recorded lengths are those of the new outputs.
  void open_new_outputs(const std::vector<std::string>& outputs) { open(outputs, "w"); }

  /// The outputs of `outputs` that are not in the directory (resume() needs every one).
  std::vector<std::string> missing(const std::vector<std::string>& outputs) const {
    std::vector<std::string> out;
    for (const auto& name : outputs)
      if (!std::filesystem::exists(file(name))) out.push_back(name);
    return out;
  }

  /// The k-th output, in the order given to start()/resume().
  std::FILE* output(std::size_t k) const { return outputs_[k]; }

  /// Flushes the outputs and writes the checkpoint: the states (each has save(archive)) and
  /// the outputs' lengths, atomically (checkpoint_writer).
  template <class... States>
  void checkpoint(const States&... states) {
    std::vector<std::int64_t> sizes;
    for (std::FILE* f : outputs_) {
      if (std::fflush(f) != 0) throw std::runtime_error("cannot write the outputs in " + dir_.string());
      sizes.push_back(std::ftell(f));
    }
    checkpoint_writer w(file(checkpoint_name).string());
    (states.save(w), ...);
    w.put(sizes);
    w.commit();
  }

  static constexpr const char* checkpoint_name = "checkpoint.bin";

private:
  void open(const std::vector<std::string>& outputs, const char* mode) {
    close();
    for (const auto& name : outputs) {
      std::FILE* f = std::fopen(file(name).c_str(), mode);
      if (!f) throw std::runtime_error("cannot open " + file(name).string());
      outputs_.push_back(f);
    }
  }
  void close() {
    for (std::FILE* f : outputs_) std::fclose(f);
    outputs_.clear();
  }

  std::filesystem::path dir_;
  std::vector<std::FILE*> outputs_;
};

} // namespace granular
