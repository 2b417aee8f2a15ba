// Shared pieces of the Python bindings: numpy broadcasting over the core's scalar functions, with
// bad elements reported by index, and the exception types seen from Python.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "whirlbench/core/errors.hpp"

namespace whirlbench::python {

namespace py = pybind11;
using namespace pybind11::literals;  // "name"_a = value: keyword arguments, py::dict fields

using DoubleArray = py::array_t<double, py::array::forcecast>;

// An optional number as a Python float, or None.
inline py::object float_or_none(const std::optional<double>& x) {
  return x ? py::object(py::float_(*x)) : py::object(py::none());
}

// An array-like as a double array (lists, scalars and integer arrays are converted).
inline DoubleArray as_array(const py::object& x) {
  DoubleArray a = DoubleArray::ensure(x);
  if (!a) throw py::error_already_set();
  return a;
}

// An InvalidParameter met at one element of a broadcast call: Python sees
// whirlbench.InvalidParameter (a ValueError) whose message is core's, prefixed by the index.
class ElementError : public std::invalid_argument {
 public:
  ElementError(const InvalidParameter& e, const std::string& where)
      : std::invalid_argument("at index " + where + ": " + e.what()),
        parameter(e.parameter()),
        value(e.value()),
        valid_range(e.valid_range()),
        index(where) {}
  std::string parameter, value, valid_range, index;
};

// numpy's broadcasting of N double arrays: the common shape and, per input, the byte strides over
// it (0 along broadcast axes). Throws ValueError (std::invalid_argument) for incompatible shapes.
template <std::size_t N>
class Broadcast {
 public:
  explicit Broadcast(const std::array<DoubleArray, N>& in) : in_(in) {
    py::ssize_t nd = 0;
    for (const auto& a : in_) nd = std::max(nd, static_cast<py::ssize_t>(a.ndim()));
    shape_.assign(static_cast<std::size_t>(nd), 1);
    for (const auto& a : in_) {
      const py::ssize_t off = nd - a.ndim();
      for (py::ssize_t k = 0; k < a.ndim(); ++k) {
        auto& s = shape_[static_cast<std::size_t>(off + k)];
        const py::ssize_t d = a.shape(k);
        if (d == s || d == 1) continue;
        if (s == 1) {
          s = d;
          continue;
        }
        throw std::invalid_argument("operands could not be broadcast together with shapes " +
                                    shapes_text());
      }
    }
    size_ = 1;
    for (auto s : shape_) size_ *= s;
    for (std::size_t i = 0; i < N; ++i) {
      const auto& a = in_[i];
      strides_[i].assign(static_cast<std::size_t>(nd), 0);
      const py::ssize_t off = nd - a.ndim();
      for (py::ssize_t k = 0; k < a.ndim(); ++k) {
        strides_[i][static_cast<std::size_t>(off + k)] = a.shape(k) == 1 ? 0 : a.strides(k);
      }
      data_[i] = reinterpret_cast<const char*>(a.data());
    }
  }

  const std::vector<py::ssize_t>& shape() const { return shape_; }
  py::ssize_t size() const { return size_; }

  // Calls fn(flat_index, values) for every element in C order; no Python API is used, so it may
  // run with the GIL released. An InvalidParameter from fn becomes an ElementError naming the
  // element's index in the broadcast shape.
  template <typename Fn>
  void for_each(Fn&& fn) const {
    for_range(0, size_, fn);
  }

  // As for_each, split into contiguous ranges over up to `threads` threads (0: every core) when
  // there are at least min_per_thread elements per thread; make() gives each thread its own
  // functor (its own caches). The error reported is that of the lowest index, as for_each's.
  template <typename MakeFn>
  void parallel_for_each(MakeFn&& make, unsigned threads = 0,
                         py::ssize_t min_per_thread = 1 << 15) const {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    const auto by_size = static_cast<unsigned>(std::max<py::ssize_t>(1, size_ / min_per_thread));
    threads = std::min(threads, by_size);
    if (threads <= 1) {
      auto fn = make();
      for_range(0, size_, fn);
      return;
    }
    std::vector<std::exception_ptr> errors(threads);
    std::vector<std::thread> pool;
    auto chunk = [&](unsigned k) {
      const py::ssize_t b = size_ * k / threads, e = size_ * (k + 1) / threads;
      try {
        auto fn = make();
        for_range(b, e, fn);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    };
    for (unsigned k = 1; k < threads; ++k) pool.emplace_back(chunk, k);
    chunk(0);
    for (auto& t : pool) t.join();
    for (auto& e : errors) {  // ranges are in index order: the first error has the lowest index
      if (e) std::rethrow_exception(e);
    }
  }

  template <typename Fn>
  void for_range(py::ssize_t begin, py::ssize_t end, Fn& fn) const {
    if (begin >= end) return;  // also an empty shape (a zero extent)
    const std::size_t nd = shape_.size();
    std::vector<py::ssize_t> idx(nd, 0);
    std::array<const char*, N> p = data_;
    for (py::ssize_t rest = begin, k = static_cast<py::ssize_t>(nd); k-- > 0;) {
      idx[static_cast<std::size_t>(k)] = rest % shape_[static_cast<std::size_t>(k)];
      rest /= shape_[static_cast<std::size_t>(k)];
      for (std::size_t i = 0; i < N; ++i) {
        p[i] += strides_[i][static_cast<std::size_t>(k)] * idx[static_cast<std::size_t>(k)];
      }
    }
    std::array<double, N> v{};
    for (py::ssize_t flat = begin; flat < end; ++flat) {
      for (std::size_t i = 0; i < N; ++i) v[i] = *reinterpret_cast<const double*>(p[i]);
      try {
        fn(flat, v);
      } catch (const InvalidParameter& e) {
        throw ElementError(e, index_text(idx));
      }
      for (std::size_t k = nd; k-- > 0;) {  // odometer increment, last axis fastest
        if (++idx[k] < shape_[k]) {
          for (std::size_t i = 0; i < N; ++i) p[i] += strides_[i][k];
          break;
        }
        for (std::size_t i = 0; i < N; ++i) p[i] -= strides_[i][k] * (shape_[k] - 1);
        idx[k] = 0;
      }
    }
  }

  template <typename T>
  py::array_t<T> output() const {
    return py::array_t<T>(shape_);
  }

 private:
  std::string shapes_text() const {
    std::string s;
    for (const auto& a : in_) {
      s += "(";
      for (py::ssize_t k = 0; k < a.ndim(); ++k)
        s += std::to_string(a.shape(k)) + (a.ndim() == 1 ? "," : (k + 1 < a.ndim() ? ", " : ""));
      s += ") ";
    }
    if (!s.empty()) s.pop_back();
    return s;
  }
  static std::string index_text(const std::vector<py::ssize_t>& idx) {
    std::string s = "(";
    for (std::size_t k = 0; k < idx.size(); ++k) {
      s += std::to_string(idx[k]);
      s += idx.size() == 1 ? "," : (k + 1 < idx.size() ? ", " : "");
    }
    return s + ")";
  }

  std::array<DoubleArray, N> in_;
  std::vector<py::ssize_t> shape_;
  py::ssize_t size_ = 0;
  std::array<std::vector<py::ssize_t>, N> strides_;
  std::array<const char*, N> data_{};
};

// A 0-d result becomes a numpy scalar (as numpy's ufuncs return), otherwise the array itself.
inline py::object finish(const py::array& a) {
  if (a.ndim() == 0) return a.attr("__getitem__")(py::tuple());
  return a;
}

// Registration of each part (one file each).
void bind_scene(py::module_& m);
void bind_closed_forms(py::module_& m);
void bind_simulate(py::module_& m);
void bind_engines(py::module_& m);

}  // namespace whirlbench::python
