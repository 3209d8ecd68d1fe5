#include "systems/framework/compiled_model.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/diagram.h"
#include "systems/framework/leaf_system.h"

namespace palpate {
namespace {

void CollectLeaves(const System& s, CompiledModel* m) {
  if (!s.is_diagram()) {
    LeafSlot slot;
    slot.system = static_cast<const LeafSystem*>(&s);
    slot.path = s.PathName();
    m->leaf_index[&s] = static_cast<int>(m->leaves.size());
    m->leaves.push_back(std::move(slot));
    return;
  }
  const auto& d = static_cast<const Diagram&>(s);
  for (int i = 0; i < d.num_subsystems(); ++i) CollectLeaves(d.subsystem(i), m);
}

bool SamePort(const InputPort& a, const InputPort& b) { return a.system == b.system && a.index == b.index; }

class Resolver {
 public:
  explicit Resolver(CompiledModel* m) : m_(m) {}

  int ResolveOutput(const OutputPort& p) const {
    if (!p.system->is_diagram()) {
      const int leaf = m_->leaf_index.at(p.system);
      return m_->leaves[leaf].output_offset + p.index;
    }
    const auto& d = static_cast<const Diagram&>(*p.system);
    return ResolveOutput(d.exported_outputs().at(p.index));
  }

  InputSource ResolveInput(const InputPort& p) {
    if (p.system == m_->root) return {InputSource::Kind::kRootInput, p.index};
    const Diagram* d = p.system->parent();
    if (d == nullptr)
      throw std::logic_error(fmt::format("input {} belongs to no diagram of '{}'", p.FullName(), m_->root->name()));
    for (const auto& c : d->connections())
      if (SamePort(c.to, p)) return {InputSource::Kind::kOutput, ResolveOutput(c.from)};
    for (int k = 0; k < static_cast<int>(d->exported_inputs().size()); ++k)
      for (const auto& inner : d->exported_inputs()[k])
        if (SamePort(inner, p)) return ResolveInput(InputPort{d, k});
    for (const auto& f : d->fixed_inputs())
      if (SamePort(f.port, p)) {
        m_->fixed_values.push_back(f.value->Clone());
        return {InputSource::Kind::kFixed, static_cast<int>(m_->fixed_values.size()) - 1};
      }
    throw std::logic_error(fmt::format("input port {} ({}) is neither connected, exported nor fixed", p.FullName(),
                                       p.description().Describe()));
  }

 private:
  CompiledModel* m_;
};

std::string OutputName(const CompiledModel& m, int o) {
  const LeafSlot& slot = m.leaves[m.output_leaf[o]];
  return slot.path + "." + slot.system->output_description(m.output_port[o]).name;
}

}  // namespace

std::shared_ptr<const CompiledModel> CompiledModel::Compile(const System& root) {
  auto m = std::make_shared<CompiledModel>();
  m->root = &root;
  CollectLeaves(root, m.get());

  // Slices of the contiguous storage.
  int outputs = 0;
  for (int l = 0; l < static_cast<int>(m->leaves.size()); ++l) {
    LeafSlot& s = m->leaves[l];
    const LeafSystem& sys = *s.system;
    s.xc_offset = m->xc_total;
    s.xc_size = sys.num_continuous_states();
    m->xc_total += s.xc_size;
    s.xd_offset = m->xd_total;
    s.xd_size = sys.num_discrete_states();
    m->xd_total += s.xd_size;
    s.xa_offset = m->xa_total;
    s.xa_size = sys.num_abstract_states();
    m->xa_total += s.xa_size;
    s.param_offset = m->param_total;
    s.param_count = sys.num_numeric_parameters();
    m->param_total += s.param_count;
    s.cache_offset = m->cache_total;
    s.cache_count = sys.num_cache_entries();
    m->cache_total += s.cache_count;
    s.input_offset = m->input_total;
    m->input_total += sys.num_input_ports();
    s.output_offset = outputs;
    for (int p = 0; p < sys.num_output_ports(); ++p) {
      m->output_leaf.push_back(l);
      m->output_port.push_back(p);
      const PortDescription& d = sys.output_description(p);
      if (d.kind == PortKind::kVector) {
        m->vector_output_offset.push_back(m->vector_output_total);
        m->vector_output_total += d.size;
      } else {
        m->vector_output_offset.push_back(-1);
      }
    }
    outputs += sys.num_output_ports();
    for (int e = 0; e < static_cast<int>(sys.events().size()); ++e) {
      const EventDeclaration& ev = sys.events()[e];
      const EventRef ref{l, e};
      if (ev.trigger == EventTrigger::kPeriodic) m->periodic_events.push_back(ref);
      if (ev.trigger == EventTrigger::kPerStep) m->per_step_events.push_back(ref);
      if (ev.trigger == EventTrigger::kInitialization) m->initialization_events.push_back(ref);
    }
    for (int w = 0; w < static_cast<int>(sys.witnesses().size()); ++w) m->witnesses.push_back({l, w});
  }

  // Resolve every leaf input to what it reads.
  Resolver resolver(m.get());
  m->input_source.resize(m->input_total);
  for (const LeafSlot& s : m->leaves)
    for (int p = 0; p < s.system->num_input_ports(); ++p)
      m->input_source[s.input_offset + p] = resolver.ResolveInput(InputPort{s.system, p});
  for (int p = 0; p < root.num_output_ports(); ++p) {
    if (root.is_diagram())
      m->root_output_source.push_back(resolver.ResolveOutput(OutputPort{&root, p}));
    else
      m->root_output_source.push_back(p);
  }

  // Direct-feedthrough graph over global outputs: u -> w if w's leaf reads u through an input w depends on.
  const int n = outputs;
  std::vector<std::vector<int>> upstream(n), downstream(n);
  for (int w = 0; w < n; ++w) {
    const LeafSlot& s = m->leaves[m->output_leaf[w]];
    const Dependencies& deps = s.system->output_dependencies(m->output_port[w]);
    for (int p = 0; p < s.system->num_input_ports(); ++p) {
      const InputSource& src = m->input_source[s.input_offset + p];
      if (src.kind == InputSource::Kind::kOutput && deps.DependsOnInput(p)) {
        upstream[w].push_back(src.index);
        downstream[src.index].push_back(w);
      }
    }
  }
  // Kahn's algorithm; what is left over lies on or behind a loop.
  std::vector<int> indegree(n), order;
  for (int w = 0; w < n; ++w) indegree[w] = static_cast<int>(upstream[w].size());
  for (int w = 0; w < n; ++w)
    if (indegree[w] == 0) order.push_back(w);
  for (std::size_t i = 0; i < order.size(); ++i)
    for (int w : downstream[order[i]])
      if (--indegree[w] == 0) order.push_back(w);
  if (static_cast<int>(order.size()) != n) {
    // Walk upstream among the leftovers until a node repeats: that stretch is a loop.
    int start = 0;
    while (indegree[start] == 0) ++start;
    std::vector<int> path;
    std::vector<int> seen(n, -1);
    int node = start;
    while (seen[node] < 0) {
      seen[node] = static_cast<int>(path.size());
      path.push_back(node);
      for (int u : upstream[node])
        if (indegree[u] > 0) {
          node = u;
          break;
        }
    }
    std::vector<int> loop(path.begin() + seen[node], path.end());
    std::reverse(loop.begin(), loop.end());  // in signal-flow order
    std::string text;
    for (int o : loop) {
      const LeafSlot& s = m->leaves[m->output_leaf[o]];
      text += OutputName(*m, o) + " -> ";
      // The input of the next system on the loop that this output feeds.
      const int next = loop[(std::find(loop.begin(), loop.end(), o) - loop.begin() + 1) % loop.size()];
      const LeafSlot& ns = m->leaves[m->output_leaf[next]];
      for (int p = 0; p < ns.system->num_input_ports(); ++p) {
        const InputSource& src = m->input_source[ns.input_offset + p];
        if (src.kind == InputSource::Kind::kOutput && src.index == o) {
          text += ns.path + "." + ns.system->input_description(p).name + " -> ";
          break;
        }
      }
      (void)s;
    }
    text += OutputName(*m, loop.front());
    throw std::logic_error(fmt::format(
        "algebraic loop in diagram '{}': {} (each output depends directly on the next input; break the loop with a "
        "ZeroOrderHold, a discrete block or an output declared Dependencies::StateOnly())",
        root.name(), text));
  }
  m->topological_order = order;
  std::vector<int> rank(n);
  for (int i = 0; i < n; ++i) rank[order[i]] = i;
  m->output_prereqs.resize(n);
  std::vector<int> mark(n, -1);
  for (int w = 0; w < n; ++w) {
    std::vector<int>& list = m->output_prereqs[w];
    std::vector<int> stack{w};
    mark[w] = w;
    while (!stack.empty()) {
      const int o = stack.back();
      stack.pop_back();
      list.push_back(o);
      for (int u : upstream[o])
        if (mark[u] != w) {
          mark[u] = w;
          stack.push_back(u);
        }
    }
    std::sort(list.begin(), list.end(), [&](int a, int b) { return rank[a] < rank[b]; });
  }

  // Which outputs reach something the derivatives or witnesses read (then a change of the state behind them must
  // restart the integrator). Reverse topological order: downstream first.
  std::vector<char> reaches(n, 0);
  for (int l = 0; l < static_cast<int>(m->leaves.size()); ++l) {
    const LeafSlot& s = m->leaves[l];
    const bool has_witnesses = !s.system->witnesses().empty();
    if (s.xc_size == 0 && !has_witnesses) continue;
    for (int p = 0; p < s.system->num_input_ports(); ++p) {
      const InputSource& src = m->input_source[s.input_offset + p];
      if (src.kind != InputSource::Kind::kOutput) continue;
      if (has_witnesses || s.system->derivative_dependencies().DependsOnInput(p)) reaches[src.index] = 1;
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    const int o = order[i];
    for (int w : downstream[o])
      if (reaches[w]) reaches[o] = 1;
  }
  for (LeafSlot& s : m->leaves) {
    bool restarts =
        !s.system->witnesses().empty() || (s.xc_size > 0 && s.system->derivative_dependencies().discrete_state);
    for (int p = 0; p < s.system->num_output_ports() && !restarts; ++p)
      if (s.system->output_dependencies(p).discrete_state && reaches[s.output_offset + p]) restarts = true;
    s.update_restarts_integrator = restarts;
  }
  return m;
}

}  // namespace palpate
