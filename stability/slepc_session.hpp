#pragma once
// Process-wide SLEPc (and PETSc, MPI) initialisation. Create exactly one SlepcSession in
// main() before any stability work; it finalises on destruction. The arguments given to
// it (everything after `--` on the cytoquake command line) go to the PETSc options
// database, so `-eps_type lobpcg` and friends select solvers at run time. It also sets
// LAPACK to one thread unless the environment says otherwise (stability/blas_threads.hpp).
// No PETSc type appears in this header.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cytoquake::stability {

class SlepcSession {
 public:
  /// `petsc_args`: PETSc/SLEPc options such as {"-eps_type", "krylovschur"}.
  explicit SlepcSession(const std::vector<std::string>& petsc_args = {});
  ~SlepcSession();
  SlepcSession(const SlepcSession&) = delete;
  SlepcSession& operator=(const SlepcSession&) = delete;

  static bool active();
  int rank() const;
  int size() const;
  /// Messages to process 0, for results computed on different processes: send() does not
  /// wait for process 0 (the text is kept until finish_sends(), which waits until every
  /// message sent is received); process 0 takes them with poll() (returns false when none has
  /// arrived) or receive() (waits for one). Each message carries an item number.
  void send(std::uint64_t item, std::string text);
  bool poll(std::uint64_t& item, std::string& text) const;
  void receive(std::uint64_t& item, std::string& text) const;
  void finish_sends();
  /// Work for another process (process 0 to process `to`; item and text as above): sent
  /// without waiting, taken there by receive_work(), which waits for the next message from
  /// process 0. Completed sends are released as new ones go out.
  void send_work(int to, std::uint64_t item, std::string text);
  void receive_work(std::uint64_t& item, std::string& text) const;

 private:
  /// The option names the user gave (without the leading '-'): those that no solver used are
  /// reported as a warning when the session ends.
  std::vector<std::string> user_options_;
  struct Pending;
  std::vector<std::shared_ptr<Pending>> sends_;
  void post(int to, int tag, std::uint64_t item, std::string text);
};

}  // namespace cytoquake::stability
