#include "sim/recorder.hpp"

#include <algorithm>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "core/Stopwatch.hpp"
#include "io/atomic_file.hpp"
#include "io/envelope_h5.hpp"
#include "io/envelope_vtu.hpp"
#include "sim/wall_force.hpp"

namespace frana::sim {

namespace fsys = std::filesystem;

namespace {

/// The envelope's settings from the case: for a [gis] case the still-water level is its
/// highest reservoir level (in local z) and the rows get their node of the prepared grid.
EnvelopeOptions envelope_options(const model::CaseSpec& spec,
                                 const std::optional<io::Georeference>& georeference) {
    EnvelopeOptions e;
    e.case_name = spec.info.name;
    e.spacing = spec.numerics.spacing;
    if (georeference) {
        e.origin = georeference->origin;
        e.crs_wkt = georeference->crs_wkt;
    }
    if (!spec.gis) return e;
    for (const model::GisReservoir& r : spec.gis->reservoirs)
        e.still_water_level =
            std::max(e.still_water_level.value_or(r.level - e.origin[2]), r.level - e.origin[2]);
    for (const model::SlidingSurface& b : spec.basal)
        if (const auto* f = std::get_if<model::HeightFieldSurface>(&b.geometry); f && f->field) {
            e.grid = f->field.get();
            break;
        }
    return e;
}

/// OUT/envelope.h5 and OUT/envelope.vtu, each written under a temporary name and renamed.
void write_envelope_files(const fsys::path& out, const Envelope& envelope) {
    io::write_atomically(out / "envelope.h5",
                         [&](const fsys::path& tmp) { io::write_envelope(tmp, envelope.data()); });
    io::write_envelope_vtu(out / "envelope.vtu", envelope.data());
}

/// The .pvd entries of the run resumed at `time`, up to that time (none without a file).
std::vector<io::PvdEntry> earlier_entries(const fsys::path& out, const Checkpoint* resumed) {
    std::vector<io::PvdEntry> entries;
    if (!resumed || !fsys::exists(out / "results.pvd")) return entries;
    const real t = resumed->state.time;
    entries = io::read_pvd(out / "results.pvd");
    std::erase_if(entries, [t](const io::PvdEntry& e) { return e.time > t; });
    return entries;
}

/// The CSV `name` in `out`, started afresh or continued up to the time of `resumed`.
GrowingCsv csv(const fsys::path& out, const char* name, const std::string& header,
               std::size_t time_column, const Checkpoint* resumed) {
    return resumed ? GrowingCsv::resume(out / name, header, time_column, resumed->state.time)
                   : GrowingCsv(out / name, header);
}

ProbeSet probes_of(const model::CaseSpec& spec, const Checkpoint* resumed) {
    ProbeSet probes(spec);
    if (resumed) probes.restore(resumed->probes);
    return probes;
}

// The envelope's rows are the basal nodes of the cloud the run starts from (the resumed one
// keeps their order); a checkpoint with an envelope continues its maxima.
Envelope envelope_of(const model::CaseSpec& spec,
                     const std::optional<io::Georeference>& georeference,
                     const model::ParticleCloud& cloud, const Checkpoint* resumed) {
    Envelope envelope(cloud, spec.materials, envelope_options(spec, georeference));
    if (resumed && resumed->envelope && !envelope.empty()) envelope.restore(*resumed->envelope);
    return envelope;
}

} // namespace

Recorder::Recorder(const model::CaseSpec& spec, const fsys::path& out,
                   const std::optional<io::Georeference>& georeference,
                   const model::ParticleCloud& cloud, const Checkpoint* resumed)
    : spec_(spec), out_(out), georeference_(georeference), probes_(probes_of(spec, resumed)),
      envelope_(envelope_of(spec, georeference, cloud, resumed)),
      series_(out / "results.pvd", earlier_entries(out, resumed)), steps_(spec.materials),
      probes_csv_(csv(out, "probes.csv", probes_.header(), 0, resumed)),
      steps_csv_(csv(out, "steps.csv", steps_.header(), 1, resumed)),
      lost_earlier_rows_(resumed && (!probes_csv_.found() || !steps_csv_.found())) {}

double Recorder::record(real time, const model::ParticleCloud& cloud, const mesh::TetMesh& mesh) {
    const Stopwatch c;
    std::vector<Vec3> forces;
    if (probes_.needs_wall_forces())
        forces = wall_forces(cloud, mesh, spec_.materials, static_cast<index_t>(spec_.walls.size()),
                             spec_.numerics.N);
    envelope_.update(time, cloud, mesh);
    probes_.sample(time, cloud, mesh, spec_.materials, forces, &envelope_);
    probes_csv_.write_line(probes_.row());
    return c.seconds();
}

double Recorder::output(real time, index_t step, const model::ParticleCloud& cloud,
                        const mesh::TetMesh& mesh) {
    const Stopwatch c;
    if (spec_.output.vtk) {
        const auto file = out_ / "vtk" / fmt::format("step_{:05}.vtu", step);
        if (georeference_)
            io::write_vtu(file, cloud, mesh, time, *georeference_);
        else
            io::write_vtu(file, cloud, mesh, time);
        series_.add(time, file);
    }
    if (!envelope_.empty()) {
        write_envelope_files(out_, envelope_);
        envelope_written_ = envelope_.data().time;
    }
    return c.seconds();
}

void Recorder::write_step(const StepRecord& record) {
    steps_csv_.write_line(steps_.row(record));
}

void Recorder::reindex(const model::ParticleCloud& cloud) {
    envelope_.reindex(cloud);
}

double Recorder::finish() {
    double seconds = 0;
    if (!envelope_.empty() && envelope_written_ != envelope_.data().time) {
        const Stopwatch c;
        write_envelope_files(out_, envelope_);
        seconds = c.seconds();
    }
    probes_csv_.close();
    steps_csv_.close();
    return seconds;
}

real Recorder::last_output_time() const {
    return series_.entries().empty() ? 0.0 : series_.entries().back().time;
}

std::optional<EnvelopeState> Recorder::envelope_state() const {
    if (envelope_.empty()) return std::nullopt;
    return envelope_.state();
}

} // namespace frana::sim
