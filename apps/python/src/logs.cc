// Flight logs and the errors that bad input raises.
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "proxima/datasets/csv_log.h"
#include "proxima/datasets/input_error.h"
#include "proxima/datasets/read_flight_log.h"
#include "proxima/offline/log_file_estimation.h"

namespace py = pybind11;

namespace proxima::python {

PyLogPtr MakeLog(FlightLog log, std::vector<std::string> notes, std::string path) {
  auto result = std::make_shared<PyLog>();
  result->log = std::move(log);
  result->notes = std::move(notes);
  result->path = std::move(path);
  return result;
}

py::dict PercentilesDict(const Percentiles& p) {
  py::dict d;
  d["median"] = p.median;
  d["p99"] = p.p99;
  d["max"] = p.max;
  d["count"] = p.count;
  return d;
}

void BindErrors(py::module_& m) {
  // Python classes with the C++ fields as attributes: InputError names the
  // file and where (line, column; byte_offset for a ULog), OptionError the
  // option. Both are ValueErrors, as std::invalid_argument becomes.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<OptionError> option_error(m, "OptionError", PyExc_ValueError);
  input_error.doc() =
      "A malformed input file. Attributes: file, line, column (1-based, 0 for the whole "
      "file), byte_offset (ULog), rule.";
  option_error.doc() = "An option this input cannot meet. Attributes: option, rule.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error.ptr())(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("column") = e.column();
      error.attr("byte_offset") = e.byte_offset();
      error.attr("rule") = e.rule();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    } catch (const OptionError& e) {
      py::object error = py::reinterpret_borrow<py::object>(option_error.ptr())(e.what());
      error.attr("option") = e.option();
      error.attr("rule") = e.rule();
      PyErr_SetObject(option_error.ptr(), error.ptr());
    }
  });
}

namespace {

// A Log from columns (name -> 1-D array, in order), metadata, notes, path.
PyLogPtr LogFromColumns(const py::dict& columns, const py::dict& metadata,
                        std::vector<std::string> notes, std::string path) {
  FlightLog log;
  for (const auto& [name, values] : columns) {
    const auto array =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
    if (!array || array.ndim() != 1) {
      throw std::invalid_argument("column '" + py::str(name).cast<std::string>() +
                                  "': not a 1-D array of numbers");
    }
    log.SetColumn(py::str(name), std::vector<double>(array.data(), array.data() + array.size()));
  }
  for (const auto& [key, value] : metadata) log.SetMetadata(py::str(key), py::str(value));
  return MakeLog(std::move(log), std::move(notes), std::move(path));
}

py::dict ColumnsOf(const PyLog& l) {
  py::dict columns;
  for (const std::string& name : l.log.column_names()) {
    const std::vector<double>& c = l.log.Column(name);
    columns[py::str(name)] = py::array_t<double>(static_cast<py::ssize_t>(c.size()), c.data());
  }
  return columns;
}

py::dict MetadataOf(const PyLog& l) {
  py::dict d;
  for (const auto& [key, value] : l.log.metadata()) d[py::str(key)] = value;
  return d;
}

}  // namespace

void BindLogs(py::module_& m) {
  py::class_<PyLog, PyLogPtr>(m, "Log", R"(A flight log: named columns of equal length and metadata.

Columns follow proxima's v1 schema (docs/log_format.md): t, x, y, z, vx, vy, vz, roll,
pitch, yaw, thrust, ... ``log["fx"]`` is a read-only NumPy view of a column, without a copy.
``Log({"t": t, "x": x, ...}, metadata={"mass_kg": "1.4"})`` builds one (e.g. from a
pandas DataFrame: ``Log(dict(frame.items()))``).)")
      .def(py::init(&LogFromColumns), py::arg("columns"), py::arg("metadata") = py::dict(),
           py::arg("notes") = std::vector<std::string>(), py::arg("path") = "",
           "A log of these columns (1-D arrays of equal length, in order).")
      .def(py::pickle(
          [](const PyLog& l) {
            return py::make_tuple(ColumnsOf(l), MetadataOf(l), l.notes, l.path);
          },
          [](const py::tuple& state) {
            return LogFromColumns(state[0].cast<py::dict>(), state[1].cast<py::dict>(),
                                  state[2].cast<std::vector<std::string>>(),
                                  state[3].cast<std::string>());
          }))
      .def_property_readonly(
          "columns", [](const PyLog& l) { return l.log.column_names(); },
          "The column names, in order.")
      .def_property_readonly("metadata", &MetadataOf, "The `# key: value` metadata, as strings.")
      .def_readonly("notes", &PyLog::notes,
                    "What reading it did: the ULog conversion, where thrust came from.")
      .def_readonly("path", &PyLog::path, "The file it was read from ('' for a result).")
      .def("__len__", [](const PyLog& l) { return l.log.num_rows(); })
      .def(
          "__getitem__",
          [](py::object self, const std::string& name) {
            const PyLog& l = self.cast<const PyLog&>();
            if (!l.log.HasColumn(name)) throw py::key_error(name);
            const std::vector<double>& column = l.log.Column(name);
            py::array_t<double> view(static_cast<py::ssize_t>(column.size()), column.data(), self);
            view.attr("setflags")(py::arg("write") = false);
            return view;
          },
          py::arg("column"), "A column as a read-only NumPy view (KeyError if absent).")
      .def("__contains__",
           [](const PyLog& l, const std::string& name) { return l.log.HasColumn(name); })
      .def(
          "to_numpy",
          [](const PyLog& l) {
            const std::vector<std::string>& names = l.log.column_names();
            const auto rows = static_cast<py::ssize_t>(l.log.num_rows());
            const auto cols = static_cast<py::ssize_t>(names.size());
            py::array_t<double> a({rows, cols});
            auto out = a.mutable_unchecked<2>();
            for (py::ssize_t c = 0; c < cols; ++c) {
              const std::vector<double>& column = l.log.Column(names[c]);
              for (py::ssize_t r = 0; r < rows; ++r) out(r, c) = column[r];
            }
            return a;
          },
          "The columns as one (rows, columns) array (a copy), in the order of `columns`.")
      .def(
          "to_pandas",
          [](py::object self) {
            const PyLog& l = self.cast<const PyLog&>();
            py::dict data;
            for (const std::string& name : l.log.column_names()) {
              data[py::str(name)] = self.attr("__getitem__")(name);
            }
            py::object frame = py::module_::import("pandas").attr("DataFrame")(
                data, py::arg("columns") = l.log.column_names());
            frame.attr("attrs")["metadata"] = self.attr("metadata");
            return frame;
          },
          "A pandas DataFrame of the columns (pandas is imported here), metadata in .attrs.")
      .def(
          "write_csv",
          [](const PyLog& l, const std::string& path) {
            py::gil_scoped_release release;
            WriteCsvLog(l.log, path);
          },
          py::arg("path"), "Writes the log as v1 CSV (what `proxima estimate -o` writes).")
      .def("__repr__", [](const PyLog& l) {
        return "<proxima.Log " + std::to_string(l.log.num_rows()) + " rows, " +
               std::to_string(l.log.column_names().size()) + " columns" +
               (l.path.empty() ? "" : " from " + l.path) + ">";
      });

  m.def(
      "read_log",
      [](const std::string& path) {
        FlightLogRead read;
        {
          py::gil_scoped_release release;
          read = ReadFlightLog(path);
        }
        return MakeLog(std::move(read.log), std::move(read.notes), path);
      },
      py::arg("path"),
      "Reads a v1 CSV or a PX4 ULog (recognised by its magic bytes) into the v1 schema. "
      "Raises InputError naming the file, line and column (byte offset for a ULog).");
}

}  // namespace proxima::python
