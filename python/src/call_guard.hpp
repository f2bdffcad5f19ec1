#pragma once
// One long call from Python: the GIL released while C++ works, the caller's progress callable
// run (with the GIL) from C++'s progress hooks, and Ctrl-C or an exception raised by that
// callable turned into a stop of the C++ work and raised again in Python once it has unwound.
#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <optional>

namespace clumpkit::python {

namespace py = pybind11;

class CallGuard {
 public:
  explicit CallGuard(py::object progress) : progress_(std::move(progress)) {}

  // True once Ctrl-C was pressed or the callable raised; polled from C++ (any thread).
  bool stopped() {
    if (stop_) return true;
    py::gil_scoped_acquire gil;
    return signalled();
  }

  // Calls the progress callable, if there is one, with `values` (converted under the GIL);
  // true when the work must stop.
  template <class... T>
  bool report(const T&... values) {
    if (stop_) return true;
    py::gil_scoped_acquire gil;
    if (signalled() || progress_.is_none()) return stop_;
    try {
      progress_(values...);
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
      stop_ = true;
    }
    return stop_;
  }

  // After the C++ work returned or threw Stopped: raises what stopped it (KeyboardInterrupt, or
  // the callable's exception).
  void raise_if_stopped() {
    if (!stop_) return;
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
    throw py::error_already_set();
  }

 private:
  // With the GIL held: true when a signal's handler raised (only the main thread, the one that
  // called, sees signals), its exception kept for raise_if_stopped.
  bool signalled() {
    if (PyErr_CheckSignals() == 0) return false;
    error_.emplace();  // fetches the pending exception (KeyboardInterrupt from the signal handler)
    stop_ = true;
    return true;
  }

  py::object progress_;
  std::atomic<bool> stop_{false};
  std::optional<py::error_already_set> error_;
};

}  // namespace clumpkit::python
