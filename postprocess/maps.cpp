#include "postprocess/maps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <gdal_utils.h>

#include "io/atomic_file.hpp"
#include "postprocess/gdal_helpers.hpp"

extern char** environ;

namespace frana::post {

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Nine evenly spaced stops of matplotlib's viridis colour map (CC0, van der Walt & Smith),
/// linear in between: perceptually uniform and readable in grey and by colour-blind readers.
constexpr std::array<std::array<double, 3>, 9> viridis_stops{{
    {0.267004, 0.004874, 0.329415},
    {0.282623, 0.140926, 0.457517},
    {0.229739, 0.322361, 0.545706},
    {0.172719, 0.448791, 0.557885},
    {0.127568, 0.566949, 0.550556},
    {0.157851, 0.683765, 0.501686},
    {0.369214, 0.788888, 0.382914},
    {0.678489, 0.863742, 0.189503},
    {0.993248, 0.906157, 0.143936},
}};

/// A gnuplot single-quoted string ('' stands for ').
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (const char c : s) {
        if (c == '\'') out += '\'';
        out += c;
    }
    return out + "'";
}
std::string quoted_path(const fs::path& p) {
    return quoted(p.string());
}

/// A gnuplot double-quoted string, for text with line breaks.
std::string dquoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

/// The full path of `program` on PATH, or empty.
fs::path on_path(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (path == nullptr) return {};
    std::stringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (dir.empty()) continue;
        const fs::path candidate = fs::path(dir) / program;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return {};
}

/// Runs gnuplot on `script`; throws std::runtime_error with its last line of output if it fails.
void run_gnuplot(const fs::path& script, const fs::path& log) {
    const fs::path gnuplot = on_path("gnuplot");
    if (gnuplot.empty()) throw std::runtime_error("gnuplot is not on PATH");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    std::string prog = gnuplot.string(), arg = script.string();
    char* argv[] = {prog.data(), arg.data(), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, gnuplot.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start gnuplot");
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw std::runtime_error("lost the gnuplot process");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::ifstream in(log);
        std::string line, last;
        while (std::getline(in, line))
            if (!line.empty()) last = line;
        throw std::runtime_error("gnuplot failed: " + last);
    }
}

/// A round length near a fifth of `width`: 1, 2 or 5 times a power of ten.
double scale_length(double width) {
    const double target = width / 5;
    const double p = std::pow(10.0, std::floor(std::log10(target)));
    for (const double m : {5.0, 2.0, 1.0})
        if (m * p <= target) return m * p;
    return p;
}

std::string length_label(double metres) {
    if (metres >= 1000) return fmt::format("{:g} km", metres / 1000);
    if (metres >= 1) return fmt::format("{:g} m", metres);
    if (metres >= 0.01) return fmt::format("{:g} cm", metres * 100);
    return fmt::format("{:g} mm", metres * 1000);
}

std::string palette() {
    std::string s = "set palette defined (";
    for (std::size_t k = 0; k < viridis_stops.size(); ++k)
        s += fmt::format("{}{} {:.6f} {:.6f} {:.6f}", k == 0 ? "" : ", ",
                         static_cast<double>(k) / (viridis_stops.size() - 1), viridis_stops[k][0],
                         viridis_stops[k][1], viridis_stops[k][2]);
    return s + ")\n";
}

/// Writes lines as gnuplot data blocks (x y, blank line between lines), CRS coordinates.
void write_lines(const fs::path& file, const Lines& lines, const Georeference& geo) {
    std::ofstream out(file);
    for (const Line& l : lines) {
        for (const Point& p : l)
            out << fmt::format("{:.3f} {:.3f}\n", p.x + geo.origin[0], p.y + geo.origin[1]);
        out << "\n";
    }
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

/// A scratch folder removed when it goes out of scope.
class Scratch {
public:
    explicit Scratch(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    ~Scratch() {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    [[nodiscard]] const fs::path& dir() const { return dir_; }

private:
    fs::path dir_;
};

} // namespace

std::string maps_unavailable() {
    static const std::string reason = [] {
        if (on_path("gnuplot").empty())
            return std::string("gnuplot is not installed (apt-get install gnuplot-nox)");
        // The pngcairo terminal must be there (gnuplot-nox has it).
        const fs::path probe = fs::temp_directory_path() / fmt::format("frana_gnuplot_probe_{}.gp",
                                                                       static_cast<long>(getpid()));
        {
            std::ofstream s(probe);
            s << "set terminal pngcairo\n";
        }
        std::string why;
        try {
            run_gnuplot(probe, fs::path(probe).replace_extension(".log"));
        } catch (const std::exception& e) {
            why = std::string("gnuplot has no pngcairo terminal (") + e.what() + ")";
        }
        std::error_code ec;
        fs::remove(probe, ec);
        fs::remove(fs::path(probe).replace_extension(".log"), ec);
        return why;
    }();
    return reason;
}

std::array<unsigned char, 3> viridis(double t) {
    if (!std::isfinite(t)) return {255, 255, 255};
    t = std::clamp(t, 0.0, 1.0) * (viridis_stops.size() - 1);
    const auto k = std::min<std::size_t>(static_cast<std::size_t>(t), viridis_stops.size() - 2);
    const double f = t - static_cast<double>(k);
    std::array<unsigned char, 3> c{};
    for (int i = 0; i < 3; ++i)
        c[i] = static_cast<unsigned char>(
            std::lround(255 * ((1 - f) * viridis_stops[k][i] + f * viridis_stops[k + 1][i])));
    return c;
}

Raster hillshade(const Raster& terrain) {
    const detail::QuietGdal quiet;
    Raster out{terrain.grid, std::vector<double>(terrain.grid.size(), nan)};
    if (terrain.grid.nx < 2 || terrain.grid.ny < 2) return out;
    detail::Dataset src = detail::memory_raster(terrain);
    const char* args[] = {"-of", "MEM", "-compute_edges", "-az", "315", "-alt", "45", nullptr};
    GDALDEMProcessingOptions* options =
        GDALDEMProcessingOptionsNew(const_cast<char**>(args), nullptr);
    if (options == nullptr) throw std::runtime_error("hillshade options: " + detail::gdal_reason());
    int usage_error = 0;
    detail::Dataset shade(GDALDataset::FromHandle(GDALDEMProcessing(
        "", GDALDataset::ToHandle(src.get()), "hillshade", nullptr, options, &usage_error)));
    GDALDEMProcessingOptionsFree(options);
    if (!shade) throw std::runtime_error("hillshade failed: " + detail::gdal_reason());
    detail::read_band(shade->GetRasterBand(1), out);
    for (double& v : out.v)
        if (!(v >= 1)) v = nan; // 0 is the hillshade's nodata
    return out;
}

namespace {

/// The gnuplot commands that draw `map` into `output`, with its data files (image and lines,
/// named after `index`) written to `dir`.
std::string map_script(const Map& map, const fs::path& output, const fs::path& dir, int index) {
    const Grid& g = map.value.grid;
    if (g.nx < 1 || g.ny < 1) throw std::runtime_error("the map is empty");
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const double v : map.value.v)
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    const bool any = std::isfinite(lo);
    if (!any) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) hi = lo + 1;

    // The image: viridis darkened by the hillshade where there is a value, the hillshade in
    // grey elsewhere, white without terrain.
    const fs::path image = dir / fmt::format("image{}.rgb", index);
    {
        std::vector<unsigned char> rgb(3 * g.size());
        for (std::size_t c = 0; c < g.size(); ++c) {
            const double v = map.value.v[c];
            const double s = c < map.shade.v.size() ? map.shade.v[c] : nan;
            const double light = std::isfinite(s) ? 0.55 + 0.45 * s / 255 : 1.0;
            std::array<unsigned char, 3> col{255, 255, 255};
            if (std::isfinite(v)) {
                col = viridis((v - lo) / (hi - lo));
                for (auto& k : col) k = static_cast<unsigned char>(std::lround(k * light));
            } else if (std::isfinite(s)) {
                const auto grey = static_cast<unsigned char>(std::lround(90 + 150 * s / 255));
                col = {grey, grey, grey};
            }
            std::copy(col.begin(), col.end(), rgb.begin() + static_cast<std::ptrdiff_t>(3 * c));
        }
        std::ofstream out(image, std::ios::binary);
        out.write(reinterpret_cast<const char*>(rgb.data()),
                  static_cast<std::streamsize>(rgb.size()));
        if (!out) throw std::runtime_error("cannot write " + image.string());
    }

    const double ox = map.geo.origin[0], oy = map.geo.origin[1];
    const double xmin = ox + g.x0 - 0.5 * g.h, xmax = ox + g.x(g.nx - 1) + 0.5 * g.h;
    const double ymin = oy + g.y0 - 0.5 * g.h, ymax = oy + g.y(g.ny - 1) + 0.5 * g.h;
    const double bar = scale_length(xmax - xmin);
    const double bx = xmin + 0.05 * (xmax - xmin), by = ymin + 0.05 * (ymax - ymin);

    {
        std::ostringstream gp;
        const double aspect = (ymax - ymin) / (xmax - xmin);
        const int width = 1100,
                  height = static_cast<int>(std::clamp(900 * aspect + 150, 450.0, 1400.0));
        gp << "reset\n"
           << fmt::format("set terminal pngcairo size {},{} font 'sans,10' noenhanced\n", width,
                          height)
           << "set output " << quoted_path(output) << "\n"
           << "set title " << dquoted(map.title + "\n" + map.subtitle) << "\n"
           << "set size ratio -1\nset tics out nomirror\nset format x '%.0f'\nset format y '%.0f'\n"
           << "set xtics rotate by -30\n"
           << fmt::format("set xrange [{:.6f}:{:.6f}]\nset yrange [{:.6f}:{:.6f}]\n", xmin, xmax,
                          ymin, ymax)
           << "set xlabel " << quoted(map.geo.crs_wkt.empty() ? "x (m)" : "easting (m)") << "\n"
           << "set ylabel " << quoted(map.geo.crs_wkt.empty() ? "y (m)" : "northing (m)") << "\n"
           << palette() << fmt::format("set cbrange [{:.9g}:{:.9g}]\n", lo, hi) << "set cblabel "
           << quoted(map.unit) << "\nset colorbox\n"
           << "set key outside bottom center horizontal box opaque\n"
           // scale bar and north arrow
           << fmt::format("set arrow 1 from {0:.6f},{1:.6f} to {2:.6f},{1:.6f} nohead lw 4 lc "
                          "rgb 'black' front\n",
                          bx, by, bx + bar)
           << fmt::format("set label 1 {} at {:.6f},{:.6f} center front\n",
                          quoted(length_label(bar)), bx + 0.5 * bar, by + 0.025 * (ymax - ymin))
           << "set arrow 2 from graph 0.94, graph 0.80 to graph 0.94, graph 0.93 head filled "
              "size screen 0.02,25 lw 3 lc rgb 'black' front\n"
           << "set label 2 'N' at graph 0.94, graph 0.96 center front font 'sans,14'\n";
        gp << "plot "
           << fmt::format("{} binary array=({},{}) dx={:.9g} dy={:.9g} origin=({:.6f},{:.6f}) "
                          "format='%uchar%uchar%uchar' with rgbimage notitle",
                          quoted_path(image), g.nx, g.ny, g.h, g.h, ox + g.x0, oy + g.y0)
           << ", '+' using (NaN):(NaN):(0) with points lc palette notitle";
        int k = 0;
        for (const MapLine& o : map.overlays) {
            if (o.lines.empty()) continue;
            const fs::path data = dir / fmt::format("lines{}_{}.dat", index, ++k);
            write_lines(data, o.lines, map.geo);
            gp << ", " << quoted_path(data) << " using 1:2 with lines lw 2 lc rgb "
               << quoted(o.colour) << (o.dashed ? " dt 2" : "") << " title " << quoted(o.label);
        }
        gp << "\nunset output\n";
        return gp.str();
    }
}

} // namespace

void render_map(const Map& map, const fs::path& work) {
    const Scratch scratch(work);
    io::write_atomically(map.png, [&](const fs::path& tmp) {
        const fs::path script = scratch.dir() / "map.gp";
        std::ofstream(script) << map_script(map, tmp, scratch.dir(), 0);
        run_gnuplot(script, scratch.dir() / "gnuplot.log");
    });
}

std::vector<std::string> render_maps(const std::vector<Map>& maps, const fs::path& work) {
    std::vector<std::string> failed;
    std::vector<fs::path> temporaries;
    bool together = true;
    {
        const Scratch scratch(work);
        try {
            std::string script;
            for (std::size_t k = 0; k < maps.size(); ++k) {
                temporaries.push_back(io::temporary_path(maps[k].png));
                script +=
                    map_script(maps[k], temporaries.back(), scratch.dir(), static_cast<int>(k));
            }
            const fs::path file = scratch.dir() / "maps.gp";
            std::ofstream(file) << script;
            run_gnuplot(file, scratch.dir() / "gnuplot.log");
            for (std::size_t k = 0; k < maps.size(); ++k) fs::rename(temporaries[k], maps[k].png);
        } catch (const std::exception&) {
            together = false;
        }
    }
    if (together) return failed;
    std::error_code ec;
    for (const fs::path& t : temporaries) fs::remove(t, ec);
    // One at a time, to tell which map fails and why.
    for (const Map& m : maps) {
        try {
            render_map(m, work);
        } catch (const std::exception& e) {
            failed.push_back(m.png.filename().string() + " (" + e.what() + ")");
        }
    }
    return failed;
}

std::vector<fs::path> render_probes(const fs::path& probes_csv, const fs::path& folder,
                                    const std::string& case_name, const fs::path& work) {
    std::vector<fs::path> written;
    std::ifstream in(probes_csv);
    std::string header;
    if (!in || !std::getline(in, header)) return written;
    std::vector<std::string> columns;
    {
        std::stringstream s(header);
        std::string c;
        while (std::getline(s, c, ',')) columns.push_back(c);
    }
    std::size_t rows = 0;
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) ++rows;
    if (columns.size() < 2 || columns[0] != "time" || rows == 0) return written;
    // Probes: a column, or name.x/.y/.z columns together.
    std::vector<std::pair<std::string, std::vector<std::size_t>>> probes;
    for (std::size_t c = 1; c < columns.size(); ++c) {
        std::string name = columns[c];
        const auto dot = name.rfind('.');
        if (dot != std::string::npos &&
            (name.substr(dot) == ".x" || name.substr(dot) == ".y" || name.substr(dot) == ".z"))
            name = name.substr(0, dot);
        if (probes.empty() || probes.back().first != name) probes.push_back({name, {}});
        probes.back().second.push_back(c);
    }
    const Scratch scratch(work);
    for (const auto& [name, cols] : probes) {
        std::string stem = name;
        for (char& ch : stem)
            if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-')) ch = '_';
        const fs::path png = folder / ("probe_" + stem + ".png");
        io::write_atomically(png, [&](const fs::path& tmp) {
            std::ostringstream gp;
            gp << "set terminal pngcairo size 900,500 font 'sans,10' noenhanced\n"
               << "set output " << quoted_path(tmp) << "\n"
               << "set datafile separator ','\nset grid\nset key top left\n"
               << "set title " << quoted(case_name + ": probe " + name) << "\n"
               << "set xlabel 'time (s)'\nset ylabel " << quoted(name) << "\nplot ";
            for (std::size_t k = 0; k < cols.size(); ++k)
                gp << (k == 0 ? "" : ", ") << quoted_path(probes_csv)
                   << " skip 1 using 1:" << cols[k] + 1 << " with lines lw 2 title "
                   << quoted(columns[cols[k]]);
            gp << "\n";
            const fs::path script = scratch.dir() / "probe.gp";
            std::ofstream(script) << gp.str();
            run_gnuplot(script, scratch.dir() / "gnuplot.log");
        });
        written.push_back(png);
    }
    return written;
}

void render_profile(const fs::path& png, const fs::path& csv, int lines, const std::string& title,
                    const fs::path& work) {
    const Scratch scratch(work);
    io::write_atomically(png, [&](const fs::path& tmp) {
        std::ostringstream gp;
        gp << "set terminal pngcairo size 900,500 font 'sans,10' noenhanced\n"
           << "set output " << quoted_path(tmp) << "\n"
           << "set datafile separator ','\nset grid\nset key off\n"
           << "set title " << quoted(title) << "\n"
           << "set xlabel 'distance along the run-up line (m)'\n"
           << "set ylabel 'run-up above still water (m)'\n"
           << fmt::format("plot for [k=1:{}] ", std::max(lines, 1)) << quoted_path(csv)
           << " skip 1 using ($1 == k ? $2 : NaN):6 with lines lw 2 lc rgb '#21918c'\n";
        const fs::path script = scratch.dir() / "profile.gp";
        std::ofstream(script) << gp.str();
        run_gnuplot(script, scratch.dir() / "gnuplot.log");
    });
}

} // namespace frana::post
