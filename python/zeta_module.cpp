/// @file zeta_module.cpp
/// @brief The `zeta` Python module (pybind11): zeta.render(path_or_grids, **settings) gives
/// NumPy arrays and stats; grids from Debian's pyopenvdb pass straight through, progress is
/// a Python callable, Ctrl-C cancels, and the GIL is released while rendering.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

// pyopenvdb (OpenVDB 10) wraps its grids with Boost.Python; its converters, registered when
// pyopenvdb is imported, hand over the grids' shared pointers without a copy.
#include <boost/python.hpp>

#include "zeta/error.h"
#include "zeta/files.h"
#include "zeta/scene_file.h"
#include "zeta/zeta.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <type_traits>

namespace py = pybind11;

namespace {

using namespace zeta;

/// How often the waiting Python thread looks at signals (Ctrl-C) and progress, seconds.
constexpr auto kPollInterval = std::chrono::milliseconds(20);

/// The OpenVDB grid inside a pyopenvdb grid object, or null if @a obj is none.
openvdb::GridBase::Ptr
gridOf(const py::handle& obj)
{
    namespace bp = boost::python;
    bp::object o(bp::handle<>(bp::borrowed(obj.ptr())));
    if (bp::extract<openvdb::FloatGrid::Ptr> f(o); f.check()) return f();
    if (bp::extract<openvdb::DoubleGrid::Ptr> d(o); d.check()) return d();
    if (bp::extract<openvdb::Vec3SGrid::Ptr> v(o); v.check()) return v();
    return nullptr;
}

openvdb::GridBase::Ptr
requireGrid(const py::handle& obj, const std::string& what)
{
    openvdb::GridBase::Ptr g = gridOf(obj);
    if (!g) {
        throw py::type_error(what + ": expected a pyopenvdb FloatGrid, DoubleGrid or Vec3SGrid, got " +
                             std::string(py::str(py::type::of(obj))));
    }
    return g;
}

/// What a setting of type T takes, as a message says it.
template <typename T>
const char*
expectedOf()
{
    if constexpr (std::is_same_v<T, bool>) return "True or False";
    else if constexpr (std::is_same_v<T, std::string>) return "a string";
    else if constexpr (std::is_same_v<T, std::uint64_t>) return "a non-negative integer";
    else if constexpr (std::is_integral_v<T>) return "an integer";
    else if constexpr (std::is_floating_point_v<T>) return "a number";
    else if constexpr (std::is_same_v<T, std::pair<int, int>>) return "a pair of integers (width, height)";
    else if constexpr (std::is_same_v<T, std::pair<double, double>>) return "a pair of numbers";
    else if constexpr (std::is_same_v<T, std::array<int, 4>>) return "4 integers (x0, y0, x1, y1)";
    else if constexpr (std::is_same_v<T, std::vector<std::string>>) return "a list of strings";
    else if constexpr (std::is_same_v<T, std::vector<double>>) return "3 numbers (or one for all three)";
    else return "a value of another type";
}

/// @a v as a T. @throw InputError naming @a key and what it takes, for a value of another type.
template <typename T>
T
castSetting(const py::handle& v, const std::string& key)
{
    // Why not int for a float setting: pybind11 takes 2 for 2.0, but a string never.
    try {
        return v.cast<T>();
    } catch (const py::cast_error&) {
        throw InputError(key + ": expected " + expectedOf<T>() + ", got " + std::string(py::repr(v)) + " (" +
                         std::string(py::str(py::type::of(v).attr("__name__"))) + ")");
    }
}

openvdb::Vec3d
vec3(const py::handle& v, const std::string& key)
{
    if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return openvdb::Vec3d(v.cast<double>());
    const auto t = castSetting<std::vector<double>>(v, key);
    if (t.size() != 3) throw InputError(key + ": expected 3 numbers (or one for all three)");
    return openvdb::Vec3d(t[0], t[1], t[2]);
}

/// Takes keyword settings one by one; what is left at the end is an unknown setting.
class Settings {
public:
    explicit Settings(const py::kwargs& kw)
    {
        for (auto item : kw) mLeft.emplace(item.first.cast<std::string>(), py::reinterpret_borrow<py::object>(item.second));
    }
    template <typename T>
    bool take(const char* key, T& out)
    {
        auto it = mLeft.find(key);
        if (it == mLeft.end()) return false;
        out = castSetting<T>(it->second, key);
        mLeft.erase(it);
        return true;
    }
    std::optional<py::object> take(const char* key)
    {
        auto it = mLeft.find(key);
        if (it == mLeft.end()) return std::nullopt;
        py::object o = it->second;
        mLeft.erase(it);
        return o;
    }
    bool takeVec3(const char* key, openvdb::Vec3d& out)
    {
        if (auto o = take(key)) {
            out = vec3(*o, key);
            return true;
        }
        return false;
    }
    void finish() const
    {
        if (!mLeft.empty()) throw py::type_error("zeta.render: unknown setting '" + mLeft.begin()->first + "'");
    }

private:
    std::map<std::string, py::object> mLeft;
};

/// The volume a zeta.render call names: a .vdb or scene file by path, or pyopenvdb grids
/// (one, or a dict of roles) in @a grids.
void
sourceOf(const py::object& source, RenderJob& job, VolumeGrids& grids, bool& fromMemory)
{
    fromMemory = !py::isinstance<py::str>(source);
    if (!fromMemory) {
        const std::string path = source.cast<std::string>();
        const bool sceneFile = hasExtension(path, ".json");
        if (sceneFile) {
            job.scene = loadSceneFile(path);
            job.sceneFile = path;
        } else {
            job.scene.volume.file = path;
        }
    } else if (py::isinstance<py::dict>(source)) {
        const py::dict d = source.cast<py::dict>();
        for (auto item : d) {
            const std::string role = item.first.cast<std::string>();
            openvdb::GridBase::Ptr g = requireGrid(item.second, "grids['" + role + "']");
            if (role == "density") grids.density = g;
            else if (role == "emission") grids.emission = g;
            else if (role == "temperature") grids.temperature = g;
            else if (role == "color") grids.color = g;
            else if (role == "velocity") grids.velocity = g;
            else throw InputError("grids: unknown role '" + role + "' (density, emission, temperature, color, velocity)");
        }
    } else {
        grids.density = requireGrid(source, "zeta.render");
    }

}

/// The volume binding's flags and the image: size, crop or tile, threads (both models).
void
frameOf(Settings& k, RenderJob& job)
{
    VolumeBinding& b = job.scene.volume;
    k.take("grid", b.density);
    std::string velocity;
    if (k.take("velocity", velocity)) b.velocity = velocity;
    k.take("sanitize", b.sanitize);
    k.take("from_level_set", b.fromLevelSet);

    RenderSettings& s = job.scene.settings;
    VdbRenderSettings& v = job.vdbRender;
    std::pair<int, int> wh;
    if (k.take("res", wh)) {
        s.width = v.width = wh.first;
        s.height = v.height = wh.second;
    }
    std::array<int, 4> c;
    if (k.take("crop", c)) s.crop = v.crop = PixelRect{c[0], c[1], c[2], c[3]};
    std::pair<int, int> t;
    if (k.take("tile", t)) {
        const int w = job.model == Model::Zeta ? s.width : v.width, h = job.model == Model::Zeta ? s.height : v.height;
        s.crop = v.crop = tileOf(t.first, t.second, w, h);
    }
    int threads = 0;
    if (k.take("threads", threads)) s.threads = v.threads = threads;

}

/// --model vdb_render's own settings.
void
vdbRenderOf(Settings& k, VdbRenderSettings& v)
{
    k.takeVec3("absorb", v.absorb);
    k.takeVec3("scatter", v.scatter);
    k.takeVec3("light_dir", v.lightDir);
    k.takeVec3("light_color", v.lightColor);
    k.take("gain", v.gain);
    k.take("cutoff", v.cutoff);
    k.take("step", v.step);
    k.take("shadow_step", v.shadowStep);
    k.takeVec3("translate", v.translate);
    openvdb::Vec3d target;
    if (k.takeVec3("lookat", target)) v.lookat = target;
    double fov;
    if (k.take("fov", fov)) v.fov = fov;
    std::string shadows(nameOf(ShadowMode::Exact));
    k.take("shadows", shadows);
    v.shadowCache = vdbRenderShadowCache("shadows", "model='vdb_render'", shadows);
    std::string simd;
    if (k.take("simd", simd)) v.simd = parseChoice<SimdMode>("simd", simd);
}

/// The medium and the lights of zeta's model.
void
mediumOf(Settings& k, RenderJob& job)
{
    Medium& m = job.scene.medium;
    openvdb::Vec3d e;
    if (k.takeVec3("extinction", e)) m.sigmaA = e;
    k.takeVec3("scattering", m.sigmaS);
    k.takeVec3("emission", m.source);
    k.take("density_scale", m.densityScale);
    k.take("anisotropy", m.anisotropy);
    k.takeVec3("ambient", job.scene.ambient);
    if (auto lights = k.take("lights")) {
        job.scene.lights.clear();
        for (auto l : lights->cast<py::list>()) {
            const py::dict d = l.cast<py::dict>();
            Light light;
            for (auto item : d) {
                const std::string key = item.first.cast<std::string>();
                if (key == "direction") light.direction = vec3(item.second, "lights: direction");
                else if (key == "position") {
                    light.position = vec3(item.second, "lights: position");
                    light.type = Light::Type::Point;
                } else if (key == "color") light.color = vec3(item.second, "lights: color");
                else if (key == "intensity") light.intensity = castSetting<double>(item.second, "lights: intensity");
                else throw InputError("lights: unknown key '" + key + "'");
            }
            job.scene.lights.push_back(light);
        }
    }
}

/// zeta's numerics, camera and accuracy mode; every choice read from zeta/options.h.
void
settingsOf(Settings& k, RenderJob& job)
{
    RenderSettings& s = job.scene.settings;
    std::string text;
    if (k.take("sampler", text)) s.sampler = parseChoice<SamplerKind>("sampler", text);
    if (k.take("quadrature", text)) s.quadrature = parseChoice<Quadrature>("quadrature", text);
    if (k.take("zeta", text)) s.zeta = parseChoice<ZetaMode>("zeta", text);
    if (k.take("simd", text)) s.simd = parseChoice<SimdMode>("simd", text);
    if (k.take("shadows", text)) s.shadows = parseChoice<ShadowMode>("shadows", text);
    k.take("table_size", s.tableSize);
    k.take("step", s.stepVoxels);
    k.take("shadow_step", s.shadowStepVoxels);
    k.take("offset", s.offset);
    k.take("jitter", s.jitter);
    k.take("seed", s.seed);
    k.takeVec3("background", s.background);
    k.take("min_transmittance", s.minTransmittance);
    k.take("aovs", s.aovs);
    k.take("dense", s.dense);
    openvdb::Vec3d point;
    if (k.takeVec3("eye", point)) s.camera.eye = point;
    if (k.takeVec3("lookat", point)) s.camera.lookat = point;
    k.takeVec3("up", s.camera.up);
    double fov;
    if (k.take("fov", fov)) s.camera.fovDegrees = fov;
    double ortho;
    if (k.take("ortho", ortho)) s.camera.orthoWidth = ortho;
    std::pair<double, double> range;
    if (k.take("clip", range)) std::tie(s.camera.clipNear, s.camera.clipFar) = range;
    k.take("deep", s.deep);
    k.take("deep_samples", s.deepSamples);
    k.take("motion_blur", s.motion.enabled);
    if (k.take("shutter", range)) std::tie(s.motion.open, s.motion.close) = range;
    k.take("fps", s.motion.fps);
    k.take("motion_samples", s.motion.samples);
    std::string integrator;
    if (k.take("integrator", integrator)) s.integrator = parseChoice<Integrator>("integrator", integrator);
    k.take("spp", s.path.spp);
    k.take("max_bounces", s.path.maxBounces);
    k.take("reference", job.accuracy.reference);
    k.take("estimate_error", job.accuracy.estimateError);
    double tolerance;
    if (k.take("tolerance", tolerance)) job.accuracy.tolerance = tolerance;
}

/// The job of a zeta.render call: its source and keyword settings over the CLI's defaults.
RenderJob
jobOf(const py::object& source, Settings& k, VolumeGrids& grids, bool& fromMemory)
{
    RenderJob job;
    std::string model(nameOf(Model::Zeta));
    k.take("model", model);
    job.model = parseChoice<Model>("model", model);
    sourceOf(source, job, grids, fromMemory);
    frameOf(k, job);
    if (job.model == Model::VdbRender) {
        vdbRenderOf(k, job.vdbRender);
        return job;
    }
    mediumOf(k, job);
    settingsOf(k, job);
    return job;
}

py::array_t<float>
arrayOf(const std::vector<float>& values, int height, int width, int channels)
{
    std::vector<py::ssize_t> shape{height, width};
    if (channels > 1) shape.push_back(channels);
    py::array_t<float> a(shape);
    std::copy(values.begin(), values.end(), a.mutable_data());
    return a;
}

/// A deep image as NumPy arrays: per pixel its sample count (HxW), every sample's R G B A Z
/// ZBack (Nx6, pixels in row order, each front to back) and layer values (NxL).
py::dict
deepOf(const DeepImage& deep)
{
    std::vector<std::uint32_t> counts;
    std::vector<float> samples, layers;
    for (std::size_t p = 0; p < deep.pixels.size(); ++p) {
        counts.push_back(std::uint32_t(deep.pixels[p].size()));
        for (const DeepSample& s : deep.pixels[p]) samples.insert(samples.end(), {s.R, s.G, s.B, s.A, s.Z, s.ZBack});
        layers.insert(layers.end(), deep.layerValues[p].begin(), deep.layerValues[p].end());
    }
    const py::ssize_t n = py::ssize_t(samples.size() / 6), l = py::ssize_t(deep.layers.size());
    py::array_t<std::uint32_t> count({py::ssize_t(deep.height), py::ssize_t(deep.width)});
    std::copy(counts.begin(), counts.end(), count.mutable_data());
    py::array_t<float> rgbaz({n, py::ssize_t(6)}), values({n, l});
    std::copy(samples.begin(), samples.end(), rgbaz.mutable_data());
    std::copy(layers.begin(), layers.end(), values.mutable_data());
    py::dict d;
    d["counts"] = count;
    d["samples"] = rgbaz;
    d["layers"] = deep.layers;
    d["layer_values"] = values;
    return d;
}

py::dict
statsOf(const RenderOutput& out)
{
    const RenderStats& s = out.stats;
    py::dict d;
    d["rays"] = s.rays;
    d["rays_hit"] = s.raysHit;
    d["samples"] = s.samples;
    d["shadow_samples"] = s.shadowSamples;
    d["spans"] = s.spans;
    d["terminated"] = s.terminated;
    d["capped_rays"] = s.cappedRays;
    d["scatterings"] = s.scatterings;
    d["majorant_violations"] = s.majorantViolations;
    d["pixels_above_tolerance"] = s.pixelsAboveTolerance;
    d["setup_seconds"] = s.setupSeconds;
    d["seconds"] = s.seconds;
    d["threads"] = s.threads;
    d["effects"] = s.effects;
    d["grid"] = out.label;
    d["warnings"] = out.warnings;
    d["total_seconds"] = out.seconds;
    if (out.reference) {
        d["reference_step"] = out.reference->stepVoxels;
        d["reference_converged"] = out.reference->converged;
    }
    if (out.error) {
        d["max_error"] = out.error->maxError;
        d["rms_error"] = out.error->rmsError;
        d["error_step"] = out.error->stepVoxels;
    }
    return d;
}

/// zeta.render: runs the render on a worker thread while this one, holding the GIL only
/// between waits, forwards progress to Python and turns Ctrl-C into a cancel.
py::dict
renderPy(const py::object& source, const std::optional<py::function>& progress, const py::kwargs& kwargs)
{
    Settings k(kwargs);
    const CancelToken* userToken = nullptr;
    if (auto c = k.take("cancel")) userToken = c->cast<const CancelToken*>();
    VolumeGrids grids;
    bool fromMemory = false;
    const RenderJob job = jobOf(source, k, grids, fromMemory);
    k.finish();

    CancelToken token;
    std::atomic<double> fraction{0.0};
    const RenderControl control([&](double f) { fraction.store(f, std::memory_order_relaxed); }, &token);
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::optional<RenderOutput> out;
    std::exception_ptr failure;  // the render's
    std::exception_ptr stopped;  // KeyboardInterrupt, or what the progress callable raised
    {
        py::gil_scoped_release release;
        std::thread worker([&] {
            try {
                out = fromMemory ? render(grids, job, control) : render(job, control);
            } catch (...) {
                failure = std::current_exception();
            }
            std::lock_guard<std::mutex> lock(m);
            done = true;
            cv.notify_one();
        });
        double reported = -1.0;
        for (;;) {
            {
                std::unique_lock<std::mutex> lock(m);
                if (cv.wait_for(lock, kPollInterval, [&] { return done; })) break;
            }
            if (stopped) continue;
            if (userToken && userToken->cancelled()) token.cancel();
            py::gil_scoped_acquire acquire;
            try {
                // Ctrl-C sets KeyboardInterrupt here; the render is told to stop, then joined.
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                const double f = fraction.load(std::memory_order_relaxed);
                if (progress && f != reported) {
                    reported = f;
                    (*progress)(f);
                }
            } catch (...) {
                stopped = std::current_exception();
                token.cancel();
            }
        }
        worker.join();
    }
    if (stopped) std::rethrow_exception(stopped);
    if (failure) std::rethrow_exception(failure);
    if (progress) (*progress)(1.0);

    const Image& image = out->image;
    py::dict result;
    result["image"] = arrayOf(image.rgba, image.height, image.width, 4);
    py::dict aovs;
    for (const auto& [name, values] : image.layers) aovs[py::str(name)] = arrayOf(values, image.height, image.width, 1);
    result["aovs"] = aovs;
    result["stats"] = statsOf(*out);
    result["window"] = py::make_tuple(image.window.x0, image.window.y0, image.window.x1, image.window.y1);
    if (out->deep) result["deep"] = deepOf(*out->deep);
    return result;
}

} // namespace

PYBIND11_MODULE(zeta, module)
{
    module.doc() = "zeta: a sparse-volume integrator for OpenVDB fog volumes";
    openvdb::initialize();
    module.attr("__version__") = zeta::kVersion;
    py::register_exception<zeta::InputError>(module, "InputError", PyExc_ValueError);
    py::register_exception<zeta::RenderCancelled>(module, "Cancelled", PyExc_RuntimeError);
    py::class_<zeta::CancelToken>(module, "CancelToken",
                                  "Pass as render(..., cancel=token); token.cancel() from any thread stops the render "
                                  "(it raises zeta.Cancelled)")
        .def(py::init<>())
        .def("cancel", &zeta::CancelToken::cancel)
        .def("reset", &zeta::CancelToken::reset)
        .def_property_readonly("cancelled", &zeta::CancelToken::cancelled);
    module.def("render", &renderPy, py::arg("source"), py::kw_only(), py::arg("progress") = py::none(),
               R"doc(Render a fog volume; returns {"image": HxWx4 float32 (RGB associated, A = 1 - T),
"aovs": {name: HxW float32}, "stats": {...}, "window": (x0, y0, x1, y1)}.

source: a .vdb path, a .json scene file, a pyopenvdb grid (the density), or a dict
{"density": grid, "emission"|"temperature": grid, "color": grid, "velocity": grid}. Settings are
keywords with the CLI's names and defaults (res=(w, h), step, extinction, scattering, emission,
lights=[{"direction": (x, y, z)}], aovs=[...], crop, tile=(i, n), threads, clip=(near, far),
motion_blur=True with shutter=(open, close), fps, motion_samples, velocity="name";
integrator="path" with spp, max_bounces, seed, tolerance (aovs=["variance"] for the noise);
deep=True adds "deep": {"counts": HxW, "samples": Nx6 R G B A Z ZBack, "layers", "layer_values"};
model="vdb_render", ...). progress(fraction) is called on this thread; cancel=zeta.CancelToken() stops the render
when another thread calls token.cancel() (zeta.Cancelled); Ctrl-C cancels (KeyboardInterrupt);
bad input raises zeta.InputError (a ValueError) naming what is wrong.)doc");
}
