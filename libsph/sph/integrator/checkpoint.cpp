#include "sph/integrator/checkpoint.hpp"

#include <cstdio>
#include <cstdlib>

#include "sph/core/error.hpp"
#include "sph/parallel/snapshot_output.hpp"

namespace sph::integrator {
namespace {

// The run state's entries, visited in one order by the writer and the reader. `f(key, value)`
// is called with a long, int or double reference.
template <class State, class F>
void visit_run_state(State& s, F&& f) {
  f("step", s.step);
  f("time", s.time);
  f("next_snapshot_time", s.next_snapshot_time);
  f("snapshot_index", s.snapshot_index);
  f("E_kin0", s.initial.kinetic);
  f("E_int0", s.initial.internal);
  f("E_pot0", s.initial.potential);
  f("p_scale0", s.initial.momentum_scale);
  f("gravity_dt", s.gravity_time_step);
  f("bins_t_begin", s.bins_t_begin);
  f("bins_t_end", s.bins_t_end);
  f("bins_now", s.bins_now);
  for (int c = 0; c < 3; ++c) {
    f("p0_" + std::to_string(c), s.initial.momentum[static_cast<std::size_t>(c)]);
    f("L0_" + std::to_string(c), s.initial.angular_momentum[static_cast<std::size_t>(c)]);
  }
}

std::string key_of(const std::string& name) {
  return "checkpoint:" + name;
}

std::string text_of(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", x);  // hex float: exact round trip
  return b;
}
std::string text_of(long x) {
  return std::to_string(x);
}
std::string text_of(int x) {
  return std::to_string(x);
}

void parse(const std::string& text, double& x) {
  x = std::strtod(text.c_str(), nullptr);
}
void parse(const std::string& text, long& x) {
  x = std::stol(text);
}
void parse(const std::string& text, int& x) {
  x = std::stoi(text);
}

}  // namespace

void write_particles(const std::string& path, io::Snapshot frame, Particles& p,
                     const std::vector<Field>& extra, const std::vector<Field>& excluded,
                     const parallel::Communicator& comm) {
  frame.particles = std::move(p);
  try {
    parallel::write_snapshot(path, frame, comm, extra, excluded);
  } catch (...) {
    p = std::move(frame.particles);
    throw;
  }
  p = std::move(frame.particles);
}

void write_checkpoint(const std::string& path, const io::SnapshotHeader& header,
                      Parameters parameters, const RunState& state, Particles& p,
                      const parallel::Communicator& comm) {
  io::Snapshot frame;
  frame.header = header;
  frame.header.time = state.time;
  frame.parameters = std::move(parameters);
  visit_run_state(state, [&](const std::string& name, const auto& value) {
    frame.parameters.emplace_back(key_of(name), text_of(value));
  });
  const std::vector<Field> all = p.fields();
  write_particles(path, std::move(frame), p, all, {}, comm);
}

RunState read_run_state(const Parameters& parameters, const std::string& where) {
  RunState s;
  visit_run_state(s, [&](const std::string& name, auto& value) {
    const std::string key = key_of(name);
    for (const auto& [k, v] : parameters)
      if (k == key) return parse(v, value);
    throw InputError(where, "checkpoint lacks the run state '" + key + "'");
  });
  return s;
}

}  // namespace sph::integrator
