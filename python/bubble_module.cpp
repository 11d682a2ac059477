// `import bubble`: the Simulation of bubble_core from Python, its state as numpy arrays.
// Keyword arguments are the settings table's keys (scene/scene_settings.h, setting_ranges.h),
// checked against the same ranges as the command line's flags.
#include "base/atomic_file.h"
#include "base/file_names.h"
#include "scene/setting_ranges.h"
#include "simulation/simulation.h"
#include "vk/context.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

namespace py = pybind11;

namespace bubble {
namespace {

// The keywords that are not numbers of the table: switches, the model, the device.
const char* const kSwitches[] = {"seed_faithful", "maccormack", "uniform_surfactant", "droplets", "cpu", "allow_outside_uris", "validate",
                                 "shape_dynamics"};

bool isSwitch(const std::string& key) {
    for (const char* s : kSwitches)
        if (key == s) return true;
    return false;
}

double numberArgument(const std::string& key, const py::handle& value) {
    if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)))
        throw py::type_error(key + " must be a number, not " + std::string(py::str(py::type::of(value).attr("__name__"))));
    return value.cast<double>();
}

// `value` as a sequence of `count` items: a TypeError naming what it must be (`items`) for a
// string or anything else, a ValueError naming what it needs (`needs`) for another length.
std::vector<py::object> sequenceArgument(const std::string& key, const py::handle& value, size_t count, const std::string& items,
                                         const std::string& needs) {
    if (py::isinstance<py::str>(value) || !py::isinstance<py::sequence>(value))
        throw py::type_error(key + " must be a sequence of " + items);
    auto sequence = value.cast<std::vector<py::object>>();
    if (sequence.size() != count) throw py::value_error(key + ": needs " + needs);
    return sequence;
}

// The first three of `items` as a world point, each coordinate within `range_key`'s range.
glm::dvec3 pointArgument(const std::string& key, const std::vector<py::object>& items, const char* range_key) {
    glm::dvec3 at;
    for (int k = 0; k < 3; ++k) {
        at[k] = numberArgument(key, items[size_t(k)]);
        if (const std::string problem = settingProblem(settingRange(range_key), at[k]); !problem.empty()) throw SettingError(key, at[k], problem);
    }
    return at;
}

SimulationSettings settingsFromKeywords(const std::string& scene, const py::kwargs& kwargs) {
    SimulationSettings s;
    s.scene = scene;
    if (const char* device = std::getenv("BUBBLE_DEVICE")) { // what the test suite pins, as for the command line
        s.device.device = device;
        s.device.device_source = "BUBBLE_DEVICE";
    }
    s.warn = [](const std::string& text) {
        py::gil_scoped_acquire gil;
        PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1);
    };
    for (const auto& [name, value] : kwargs) {
        const std::string key = py::str(name);
        if (isSimulationKey(key)) {
            s.set(key, numberArgument(key, value));
        } else if (isSwitch(key)) {
            if (!py::isinstance<py::bool_>(value)) throw py::type_error(key + " must be True or False");
            const bool on = value.cast<bool>();
            if (key == "seed_faithful") s.seed_faithful = on;
            else if (key == "maccormack") s.maccormack = on;
            else if (key == "uniform_surfactant") s.uniform_surfactant = on;
            else if (key == "droplets") s.droplets = on;
            else if (key == "cpu") s.cpu = on;
            else if (key == "allow_outside_uris") s.allow_outside_uris = on;
            else if (key == "shape_dynamics") s.shape_dynamics = on;
            else s.device.validate = on;
        } else if (key == "model") {
            if (!py::isinstance<py::str>(value)) throw py::type_error("model must be a string: \"chemomechanical\" or \"stam\"");
            const std::string model = py::str(value);
            const auto named = filmModelNamed(model);
            if (!named) throw py::value_error("model: '" + model + "' is not chemomechanical or stam");
            s.model = *named;
        } else if (key == "animation") { // as --animation: a name, an index, or "none"
            if (value.is_none()) continue; // the scene's first
            if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::str>(value) || py::isinstance<py::int_>(value)))
                throw py::type_error("animation must be the scene's animation by name (str) or index (int), or \"none\"");
            s.animation = std::string(py::str(value));
        } else if (key == "max_memory_gb") { // refused runs estimated over it, as --max-memory-gb
            const double gb = numberArgument(key, value);
            if (!(gb > 0 && gb <= 1e6)) throw py::value_error("max_memory_gb: " + settingNumber(gb) + " is outside (0, 1e6] GB");
            s.max_memory_bytes = gb * 1e9;
        } else if (key == "device") {
            if (value.is_none()) continue; // the default choice
            if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::str>(value) || py::isinstance<py::int_>(value)))
                throw py::type_error("device must be a part of the device's name (str) or its index (int)");
            s.device.device = py::str(value);
            s.device.device_source = "device";
        } else if (key == "burst_at") {
            const auto point = sequenceArgument(key, value, 3, "three numbers (x, y, z)", "three coordinates (x, y, z), world coordinates");
            s.burst_at = pointArgument(key, point, "burst_at");
        } else if (key == "poke") { // as --poke: (x, y, z, speed)
            const auto poke = sequenceArgument(key, value, 4, "four numbers (x, y, z, speed)", "(x, y, z, speed): a world point and a speed in m/s");
            const glm::dvec3 at = pointArgument(key, poke, "poke_at");
            s.poke_speed = numberArgument("poke", poke[3]);
            if (const std::string problem = settingProblem(settingRange("poke_speed"), s.poke_speed); !problem.empty())
                throw SettingError("poke", s.poke_speed, "its speed " + problem);
            s.poke_at = at;
        } else {
            throw py::type_error("Simulation() got an unexpected keyword argument '" + key + "'");
        }
    }
    return s;
}

// A copy of `values` as an array of `shape` (C order).
template <typename T> py::array_t<T> array(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
    py::array_t<T> out(shape);
    std::copy(values.begin(), values.end(), out.mutable_data());
    return out;
}

py::array_t<double> vectors(const std::vector<glm::dvec3>& values, std::vector<py::ssize_t> shape) {
    py::array_t<double> out(shape);
    double* data = out.mutable_data();
    for (size_t i = 0; i < values.size(); ++i)
        for (int k = 0; k < 3; ++k) data[3 * i + size_t(k)] = values[i][k];
    return out;
}

// A path for a file: no NUL (the C++ side would stop reading there).
std::string checkedPath(const std::string& path, const char* what) {
    if (path.find('\0') != std::string::npos) throw py::value_error(std::string(what) + ": the path holds a NUL character");
    return path;
}

// Steps between checks for Ctrl-C: each check takes the GIL back.
constexpr long kStepsBetweenSignalChecks = 10;

class PySimulation {
public:
    PySimulation(const std::string& scene, const py::kwargs& kwargs)
        : sim_(std::make_unique<Simulation>(settingsFromKeywords(checkedPath(scene, "scene"), kwargs))), scene_(scene) {}

    // As `simulate --steps`: at most 1e8 at once, interrupted between steps by Ctrl-C (the
    // state stays the one after the last whole step).
    void step(long long n) {
        if (n < 0 || n > 100000000) throw py::value_error("step: " + std::to_string(n) + " steps is outside [0, 1e8]");
        for (long long done = 0; done < n;) {
            const long chunk = long(std::min<long long>(n - done, kStepsBetweenSignalChecks));
            {
                py::gil_scoped_release release;
                sim_->step(chunk);
            }
            done += chunk;
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        }
        requireNoValidationErrors();
    }
    py::array_t<float> thicknessNm() const { return array(sim_->thicknessNm(), cells()); }
    py::array_t<float> surfactant() const { return array(sim_->surfactant(), cells()); }
    py::array_t<double> velocityWorld() const { return vectors(sim_->velocityWorld(), cells(3)); }
    py::array_t<double> cellPositions() const { return vectors(sim_->cellPositions(), cells(3)); }
    py::dict stats() const { return py::module_::import("json").attr("loads")(sim_->stats().dump()); }
    // The scene's films (its mesh nodes) in node order, each with its patches: the arrays' first
    // axis from `first_patch` to `patch_end` is that film's.
    py::list films() const {
        py::list out;
        const std::vector<FilmPhysics> ranges = sim_->filmRanges();
        for (size_t f = 0; f < ranges.size(); ++f) {
            py::dict film;
            film["node"] = sim_->films()[f].node;
            film["name"] = sim_->films()[f].name;
            film["first_patch"] = ranges[f].first_patch;
            film["patch_end"] = ranges[f].patch_end;
            out.append(film);
        }
        return out;
    }
    py::object render(const std::optional<std::string>& path, int width, int height, const std::string& background) {
        if (path) outputPath(*path, "render");
        if (background != "sky" && background != "none")
            throw py::value_error("background: '" + background + "' is not sky or none");
        const bool transparent = background == "none";
        std::vector<float> rgba;
        {
            py::gil_scoped_release release;
            if (path) sim_->render(*path, width, height, transparent);
            else rgba = sim_->render(width, height, transparent);
        }
        requireNoValidationErrors();
        if (path) return py::none();
        return array(rgba, {height, width, 4});
    }
    void exportGltf(const std::string& path, uint32_t tessellation, int texture_bits) {
        outputPath(path, "export_gltf");
        if (lowerExtension(path) != ".glb") throw py::value_error(path + ": export_gltf writes a glTF binary (.glb)");
        if (tessellation < 1 || tessellation > 128) throw py::value_error("tessellation: " + std::to_string(tessellation) + " is outside [1, 128]");
        {
            py::gil_scoped_release release;
            writeFileAtomically(path, sim_->exportGlb(sim_->state(), tessellation, texture_bits));
        }
        requireNoValidationErrors();
    }
    void saveState(const std::string& path) const {
        outputPath(path, "save_state");
        py::gil_scoped_release release;
        sim_->saveState(path);
    }
    void loadState(const std::string& path) {
        checkedPath(path, "load_state");
        py::gil_scoped_release release;
        sim_->loadState(path);
    }
    const Simulation& simulation() const { return *sim_; }

private:
    // An output's path: no NUL, not the scene the simulation read (the command line's rule:
    // an output is never one of the inputs).
    void outputPath(const std::string& path, const char* what) const {
        checkedPath(path, what);
        std::error_code ec;
        if (std::filesystem::equivalent(path, scene_, ec))
            throw py::value_error(std::string(what) + ": '" + path + "' is the simulation's scene; an output cannot be one of its inputs");
    }
    // As the command line fails a run with them (the validation layer: BUBBLE_VALIDATE=1 or validate=True).
    void requireNoValidationErrors() {
        if (const vk::Context* context = sim_->context(); context && context->validationErrorCount())
            throw std::runtime_error(std::to_string(context->validationErrorCount()) + " Vulkan validation error(s); last: " +
                                     context->lastValidationMessage());
    }
    std::vector<py::ssize_t> cells(py::ssize_t components = 0) const {
        const auto n = py::ssize_t(sim_->grid().n);
        std::vector<py::ssize_t> shape = {py::ssize_t(sim_->grid().patches), n, n};
        if (components) shape.push_back(components);
        return shape;
    }
    std::unique_ptr<Simulation> sim_;
    std::string scene_;
};

} // namespace
} // namespace bubble

PYBIND11_MODULE(bubble, m) {
    using namespace bubble;
    m.doc() = "Soap-bubble films simulated on Vulkan: the film's thickness, surfactant and flow as numpy arrays.";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) { // bad settings or files, SettingError among them
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });
    py::dict ranges;
    for (const SettingRange& r : kSettingRanges)
        if (isSimulationKey(r.key)) ranges[r.key] = py::make_tuple(r.min, r.max, r.unit);
    m.attr("SETTINGS") = ranges;
    py::class_<PySimulation>(m, "Simulation")
        .def(py::init<const std::string&, const py::kwargs&>(), py::arg("scene"))
        .def("step", &PySimulation::step, py::arg("n") = 1)
        .def("thickness_nm", &PySimulation::thicknessNm)
        .def("surfactant", &PySimulation::surfactant)
        .def("velocity_world", &PySimulation::velocityWorld)
        .def("cell_positions", &PySimulation::cellPositions)
        .def("stats", &PySimulation::stats)
        .def("films", &PySimulation::films)
        .def("render", &PySimulation::render, py::arg("path") = py::none(), py::arg("width") = 1280, py::arg("height") = 720,
             py::arg("background") = "sky")
        .def("export_gltf", &PySimulation::exportGltf, py::arg("path"), py::arg("tessellation") = 16, py::arg("texture_bits") = 16)
        .def("save_state", &PySimulation::saveState, py::arg("path"))
        .def("load_state", &PySimulation::loadState, py::arg("path"))
        .def_property_readonly("patches", [](const PySimulation& s) { return s.simulation().grid().patches; })
        .def_property_readonly("resolution", [](const PySimulation& s) { return s.simulation().grid().n; })
        .def_property_readonly("steps", [](const PySimulation& s) { return s.simulation().totalSteps(); })
        .def_property_readonly("time_s", [](const PySimulation& s) { return s.simulation().time(); });
}
