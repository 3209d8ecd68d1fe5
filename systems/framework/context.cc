#include "systems/framework/context.h"

#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/leaf_system.h"

namespace palpate {

// Marks one evaluation (an output, or a leaf's derivatives) on the context's stack for its duration, however it
// ends. The stack is sized at construction, so this allocates nothing.
class EvalScope {
 public:
  EvalScope(const Context& c, int output, int leaf) : c_(c) {
    Context::EvalFrame& f = c.eval_stack_[static_cast<std::size_t>(c.eval_depth_++)];
    f.output = output;
    f.leaf = leaf;
    f.wants = -1;
    if (output >= 0) c.computing_[static_cast<std::size_t>(output)] = 1;
  }
  ~EvalScope() {
    const int o = c_.eval_stack_[static_cast<std::size_t>(--c_.eval_depth_)].output;
    if (o >= 0) c_.computing_[static_cast<std::size_t>(o)] = 0;
  }
  EvalScope(const EvalScope&) = delete;
  EvalScope& operator=(const EvalScope&) = delete;

 private:
  const Context& c_;
};

// --- LeafContext ---------------------------------------------------------------------------------------------------

double LeafContext::time() const { return root_->time_; }

Eigen::Map<const Eigen::VectorXd> LeafContext::continuous_state() const {
  const LeafSlot& s = root_->model_->leaves[leaf_];
  return Eigen::Map<const Eigen::VectorXd>(root_->xc_view_ + s.xc_offset, s.xc_size);
}

Eigen::Map<const Eigen::VectorXd> LeafContext::discrete_state() const {
  if (root_->eval_depth_ > 0) {
    const Context::EvalFrame& f = root_->eval_stack_[static_cast<std::size_t>(root_->eval_depth_ - 1)];
    if (f.leaf == leaf_ && f.output >= 0 &&
        !root_->model_->leaves[leaf_].system->output_dependencies(root_->model_->output_port[f.output]).discrete_state)
      root_->CheckStateRead(leaf_, "its discrete state");
  }
  const LeafSlot& s = root_->model_->leaves[leaf_];
  return Eigen::Map<const Eigen::VectorXd>(root_->xd_.data() + s.xd_offset, s.xd_size);
}

const AbstractValue& LeafContext::abstract_state_value(int index) const {
  if (root_->eval_depth_ > 0) {
    const Context::EvalFrame& f = root_->eval_stack_[static_cast<std::size_t>(root_->eval_depth_ - 1)];
    if (f.leaf == leaf_ && f.output >= 0 &&
        !root_->model_->leaves[leaf_].system->output_dependencies(root_->model_->output_port[f.output]).discrete_state)
      root_->CheckStateRead(leaf_, "its abstract state");
  }
  const LeafSlot& s = root_->model_->leaves[leaf_];
  return *root_->xa_[s.xa_offset + index];
}

Eigen::Map<const Eigen::VectorXd> LeafContext::numeric_parameter(int index) const {
  const LeafSlot& s = root_->model_->leaves[leaf_];
  const Eigen::VectorXd& p = root_->params_[s.param_offset + index];
  return Eigen::Map<const Eigen::VectorXd>(p.data(), p.size());
}

const LeafSystem& LeafContext::system() const { return *root_->model_->leaves[leaf_].system; }

const double* LeafContext::EvalVectorInputData(int port) const { return root_->EvalLeafVectorInput(leaf_, port); }
const AbstractValue& LeafContext::EvalAbstractInputValue(int port) const {
  return root_->EvalLeafAbstractInput(leaf_, port);
}
const AbstractValue& LeafContext::EvalCacheValue(int index) const { return root_->EvalLeafCache(leaf_, index); }

// --- State ---------------------------------------------------------------------------------------------------------

Eigen::Map<Eigen::VectorXd> State::continuous() {
  const LeafSlot& s = root_->model_->leaves[leaf_];
  if (!unrestricted_)
    throw std::logic_error(
        fmt::format("system '{}': a discrete update may not change the continuous state (use a "
                    "witness handler or an initialization update)",
                    s.path));
  return Eigen::Map<Eigen::VectorXd>(root_->xc_next_.data() + s.xc_offset, s.xc_size);
}

Eigen::Map<Eigen::VectorXd> State::discrete() {
  const LeafSlot& s = root_->model_->leaves[leaf_];
  return Eigen::Map<Eigen::VectorXd>(root_->xd_next_.data() + s.xd_offset, s.xd_size);
}

AbstractValue& State::abstract_value(int index) {
  const LeafSlot& s = root_->model_->leaves[leaf_];
  if (index < 0 || index >= s.xa_size)
    throw std::out_of_range(fmt::format("system '{}' has no abstract state {}", s.path, index));
  return *root_->xa_next_[s.xa_offset + index];
}

// --- Context -------------------------------------------------------------------------------------------------------

Context::Context(std::shared_ptr<const CompiledModel> model) : model_(std::move(model)) {
  const CompiledModel& m = *model_;
  xc_.resize(m.xc_total);
  xd_.resize(m.xd_total);
  for (const LeafSlot& s : m.leaves) {
    const LeafSystem& sys = *s.system;
    xc_.segment(s.xc_offset, s.xc_size) = sys.continuous_initial_;
    xd_.segment(s.xd_offset, s.xd_size) = sys.discrete_initial_;
    for (const auto& a : sys.abstract_initial_) {
      xa_.push_back(a->Clone());
      xa_next_.push_back(a->Clone());
    }
    for (const auto& p : sys.parameter_defaults_) params_.push_back(p);
    for (const auto& c : sys.cache_models_) caches_.push_back(c->Clone());
    for (int p = 0; p < sys.num_output_ports(); ++p)
      abstract_outputs_.push_back(sys.abstract_output_models_[p] ? sys.abstract_output_models_[p]->Clone() : nullptr);
  }
  xc_view_ = xc_.data();
  xc_next_ = xc_;
  xd_next_ = xd_;
  vector_outputs_.setZero(m.vector_output_total);
  output_stamps_.assign(m.output_leaf.size(), 0);
  cache_stamps_.assign(caches_.size(), 0);
  root_inputs_.resize(m.root->num_input_ports());
  for (int l = 0; l < static_cast<int>(m.leaves.size()); ++l) {
    LeafContext lc;
    lc.root_ = this;
    lc.leaf_ = l;
    leaf_contexts_.push_back(lc);
    State st;
    st.root_ = this;
    st.leaf_ = l;
    leaf_states_.push_back(st);
  }
  touched_epoch_.assign(m.leaves.size(), 0);
  touched_.reserve(m.leaves.size());
  eval_stack_.resize(m.output_leaf.size() + 2);
  computing_.assign(m.output_leaf.size(), 0);
}

Context::~Context() = default;

const System& Context::system() const { return *model_->root; }

void Context::SetTime(double t) {
  time_ = t;
  ++stamp_;
}

Eigen::VectorXd& Context::get_mutable_continuous_state() {
  ++stamp_;
  return xc_;
}

Eigen::VectorXd& Context::get_mutable_discrete_state() {
  ++stamp_;
  return xd_;
}

int Context::leaf_index(const System& leaf) const {
  auto it = model_->leaf_index.find(&leaf);
  if (it == model_->leaf_index.end()) ThrowNotALeaf(leaf);
  return it->second;
}

void Context::ThrowNotALeaf(const System& s) const {
  throw std::invalid_argument(
      fmt::format("system '{}' is not a block of '{}' (this context's system)", s.PathName(), model_->root->name()));
}

Eigen::Map<Eigen::VectorXd> Context::get_mutable_continuous_state(const System& leaf) {
  const LeafSlot& s = model_->leaves[leaf_index(leaf)];
  ++stamp_;
  return Eigen::Map<Eigen::VectorXd>(xc_.data() + s.xc_offset, s.xc_size);
}

Eigen::Map<const Eigen::VectorXd> Context::continuous_state(const System& leaf) const {
  return leaf_contexts_[leaf_index(leaf)].continuous_state();
}

Eigen::Map<Eigen::VectorXd> Context::get_mutable_discrete_state(const System& leaf) {
  const LeafSlot& s = model_->leaves[leaf_index(leaf)];
  ++stamp_;
  return Eigen::Map<Eigen::VectorXd>(xd_.data() + s.xd_offset, s.xd_size);
}

Eigen::Map<const Eigen::VectorXd> Context::discrete_state(const System& leaf) const {
  return leaf_contexts_[leaf_index(leaf)].discrete_state();
}

AbstractValue& Context::get_mutable_abstract_state(const System& leaf, int index) {
  const LeafSlot& s = model_->leaves[leaf_index(leaf)];
  if (index < 0 || index >= s.xa_size)
    throw std::out_of_range(fmt::format("system '{}' has no abstract state {}", s.path, index));
  ++stamp_;
  return *xa_[s.xa_offset + index];
}

void Context::SetNumericParameter(const System& leaf, int index, const Eigen::VectorXd& value) {
  const LeafSlot& s = model_->leaves[leaf_index(leaf)];
  if (index < 0 || index >= s.param_count)
    throw std::out_of_range(fmt::format("system '{}' has no numeric parameter {}", s.path, index));
  Eigen::VectorXd& p = params_[s.param_offset + index];
  if (p.size() != value.size())
    throw std::invalid_argument(fmt::format("numeric parameter '{}' of '{}' has size {}, got {}",
                                            s.system->numeric_parameter_name(index), s.path, p.size(), value.size()));
  p = value;
  ++stamp_;
}

const LeafContext& Context::leaf_context(const System& leaf) const { return leaf_contexts_[leaf_index(leaf)]; }

AbstractValue& Context::mutable_cache_value(int leaf, int index) const {
  return *caches_[model_->leaves[leaf].cache_offset + index];
}

void Context::FixInputPort(int index, const Eigen::VectorXd& value) {
  const System& root = *model_->root;
  const PortDescription& d = root.input_description(index);
  if (d.kind != PortKind::kVector || d.size != value.size())
    throw std::invalid_argument(fmt::format("cannot fix input port '{}' of '{}' ({}) with a vector of size {}", d.name,
                                            root.name(), d.Describe(), value.size()));
  if (root_inputs_[index])
    root_inputs_[index]->get_mutable<Eigen::VectorXd>() = value;
  else
    root_inputs_[index] = std::make_unique<Value<Eigen::VectorXd>>(value);
  ++stamp_;
}

void Context::FixInputPortAbstract(int index, const AbstractValue& value) {
  const System& root = *model_->root;
  const PortDescription& d = root.input_description(index);
  if (d.kind != PortKind::kAbstract || d.type != value.type())
    throw std::invalid_argument(fmt::format("cannot fix input port '{}' of '{}' ({}) with a value of type {}", d.name,
                                            root.name(), d.Describe(), value.type_name()));
  if (root_inputs_[index])
    root_inputs_[index]->SetFrom(value);
  else
    root_inputs_[index] = value.Clone();
  ++stamp_;
}

// --- Evaluation ----------------------------------------------------------------------------------------------------

void Context::ComputeOutput(int o) const {
  if (computing_[static_cast<std::size_t>(o)]) ThrowReentry(o);
  const CompiledModel& m = *model_;
  const int leaf = m.output_leaf[o];
  EvalScope scope(*this, o, leaf);
  const LeafSystem& sys = *m.leaves[leaf].system;
  const int port = m.output_port[o];
  const int offset = m.vector_output_offset[o];
  if (offset >= 0) {
    Eigen::Map<Eigen::VectorXd> out(vector_outputs_.data() + offset, sys.output_description(port).size);
    sys.vector_calcs_[port](leaf_contexts_[leaf], out);
  } else {
    sys.abstract_calcs_[port](leaf_contexts_[leaf], abstract_outputs_[o].get());
  }
  output_stamps_[o] = stamp_;
}

void Context::EnsureOutput(int o) const {
  if (output_stamps_[o] == stamp_) return;
  for (int q : model_->output_prereqs[o])
    if (output_stamps_[q] != stamp_) ComputeOutput(q);
}

double* Context::vector_output_data(int o) const { return vector_outputs_.data() + model_->vector_output_offset[o]; }

namespace {
std::string OutputName(const CompiledModel& m, int o) {
  const LeafSlot& slot = m.leaves[m.output_leaf[o]];
  return slot.path + "." + slot.system->output_description(m.output_port[o]).name;
}
}  // namespace

// The checks run on every read while something is computed, so the usual case (an output that depends on all its
// block's inputs, or reads no state of a block that declares it does) costs a few loads; the messages are built
// out of line.
namespace {
const Dependencies& FrameDependencies(const CompiledModel& m, const LeafSystem& sys, int output) {
  return output >= 0 ? sys.output_dependencies(m.output_port[output]) : sys.derivative_dependencies();
}
}  // namespace

void Context::CheckInputRead(int leaf, int port) const {
  const EvalFrame& f = eval_stack_[static_cast<std::size_t>(eval_depth_ - 1)];
  const LeafSlot& s = model_->leaves[leaf];
  const bool output = f.output >= 0;
  const Dependencies& deps = FrameDependencies(*model_, *s.system, f.output);
  if (deps.DependsOnInput(port)) return;
  const std::string input = s.path + "." + s.system->input_description(port).name;
  if (output)
    throw std::logic_error(fmt::format(
        "output {} reads input {}, which its declared Dependencies leave out: declare it (Dependencies::Inputs, "
        "AllInputs or All), or the diagram's loop check cannot see the direct feedthrough",
        OutputName(*model_, f.output), input));
  throw std::logic_error(fmt::format(
      "the derivatives of '{}' read input {}, which the derivative Dependencies given to DeclareContinuousState "
      "leave out: declare it",
      s.path, input));
}

void Context::CheckStateRead(int leaf, const char* what) const {
  const EvalFrame& f = eval_stack_[static_cast<std::size_t>(eval_depth_ - 1)];
  throw std::logic_error(fmt::format(
      "output {} reads {}, which its declared Dependencies leave out (declare Dependencies::StateOnly or All): the "
      "simulator would not restart the integrator when the state changes",
      OutputName(*model_, f.output), what));
}

void Context::ThrowReentry(int o) const {
  int first = 0;
  while (first < eval_depth_ && eval_stack_[static_cast<std::size_t>(first)].output != o) ++first;
  std::vector<int> chain;
  for (int k = first; k < eval_depth_; ++k) {
    const EvalFrame& f = eval_stack_[static_cast<std::size_t>(k)];
    if (f.output >= 0) chain.push_back(f.output);
    const bool next_is_wanted = k + 1 < eval_depth_ && eval_stack_[static_cast<std::size_t>(k) + 1].output == f.wants;
    if (f.wants >= 0 && f.wants != o && !next_is_wanted) chain.push_back(f.wants);
  }
  std::string cycle;
  for (int c : chain) cycle += OutputName(*model_, c) + " -> ";
  cycle += OutputName(*model_, o);
  throw std::logic_error(fmt::format(
      "output {} is needed again while it is being computed (a cycle: {}); a declared Dependencies leaves out "
      "something an output reads, so Build() saw no loop",
      OutputName(*model_, o), cycle));
}

const void* Context::InputSourceData(int leaf, int port, bool abstract) const {
  const CompiledModel& m = *model_;
  if (eval_depth_ > 0) {
    const EvalFrame& f = eval_stack_[static_cast<std::size_t>(eval_depth_ - 1)];
    if (f.leaf == leaf) {
      const LeafSystem& sys = *m.leaves[leaf].system;
      const Dependencies& deps =
          f.output >= 0 ? sys.output_deps_[static_cast<std::size_t>(m.output_port[f.output])] : sys.derivative_deps_;
      if (!deps.all_inputs) CheckInputRead(leaf, port);
    }
  }
  const InputSource& src = m.input_source[m.leaves[leaf].input_offset + port];
  switch (src.kind) {
    case InputSource::Kind::kOutput:
      if (eval_depth_ > 0) eval_stack_[static_cast<std::size_t>(eval_depth_ - 1)].wants = src.index;
      EnsureOutput(src.index);
      if (abstract) return abstract_outputs_[src.index].get();
      return vector_outputs_.data() + m.vector_output_offset[src.index];
    case InputSource::Kind::kRootInput: {
      const AbstractValue* v = root_inputs_[src.index].get();
      if (v == nullptr)
        throw std::logic_error(
            fmt::format("input port '{}' of '{}' has no value: connect it or fix it with "
                        "Context::FixInputPort({}, ...)",
                        m.root->input_description(src.index).name, m.root->name(), src.index));
      if (abstract) return v;
      return v->get<Eigen::VectorXd>().data();
    }
    case InputSource::Kind::kFixed: {
      const AbstractValue* v = m.fixed_values[src.index].get();
      if (abstract) return v;
      return v->get<Eigen::VectorXd>().data();
    }
  }
  return nullptr;
}

const double* Context::EvalLeafVectorInput(int leaf, int port) const {
  return static_cast<const double*>(InputSourceData(leaf, port, false));
}

const AbstractValue& Context::EvalLeafAbstractInput(int leaf, int port) const {
  return *static_cast<const AbstractValue*>(InputSourceData(leaf, port, true));
}

const AbstractValue& Context::EvalLeafCache(int leaf, int index) const {
  const LeafSlot& s = model_->leaves[leaf];
  const int c = s.cache_offset + index;
  const auto& calc = s.system->cache_calcs_[index];
  if (calc && cache_stamps_[c] != stamp_) {
    calc(leaf_contexts_[leaf], caches_[c].get());
    cache_stamps_[c] = stamp_;
  }
  return *caches_[c];
}

Eigen::Map<const Eigen::VectorXd> Context::EvalVectorOutput(int index) const {
  const int o = model_->root_output_source.at(index);
  if (model_->vector_output_offset[o] < 0)
    throw std::logic_error(fmt::format("output port '{}' of '{}' is abstract; use EvalOutput<T>",
                                       model_->root->output_description(index).name, model_->root->name()));
  if (eval_depth_ > 0) eval_stack_[static_cast<std::size_t>(eval_depth_ - 1)].wants = o;
  EnsureOutput(o);
  return Eigen::Map<const Eigen::VectorXd>(vector_outputs_.data() + model_->vector_output_offset[o],
                                           model_->root->output_description(index).size);
}

const AbstractValue& Context::EvalAbstractOutput(int index) const {
  const int o = model_->root_output_source.at(index);
  if (model_->vector_output_offset[o] >= 0)
    throw std::logic_error(fmt::format("output port '{}' of '{}' is a vector port; use EvalVectorOutput",
                                       model_->root->output_description(index).name, model_->root->name()));
  if (eval_depth_ > 0) eval_stack_[static_cast<std::size_t>(eval_depth_ - 1)].wants = o;
  EnsureOutput(o);
  return *abstract_outputs_[o];
}

void Context::CalcTimeDerivatives(Eigen::Ref<Eigen::VectorXd> xdot) const {
  for (int l = 0; l < static_cast<int>(model_->leaves.size()); ++l) {
    const LeafSlot& s = model_->leaves[l];
    if (s.xc_size == 0) continue;
    EvalScope scope(*this, -1, l);
    s.system->CalcTimeDerivatives(leaf_contexts_[l], xdot.segment(s.xc_offset, s.xc_size));
  }
}

void Context::CalcWitnesses(double* values) const {
  const auto& table = model_->witnesses;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const WitnessRef& w = table[i];
    values[i] = model_->leaves[w.leaf].system->witnesses()[w.witness].function(leaf_contexts_[w.leaf]);
  }
}

// --- Events --------------------------------------------------------------------------------------------------------

void Context::BeginUpdate(int leaf, bool unrestricted) {
  const LeafSlot& s = model_->leaves[leaf];
  if (touched_epoch_[leaf] != epoch_) {
    touched_epoch_[leaf] = epoch_;
    touched_.push_back(leaf);
    xd_next_.segment(s.xd_offset, s.xd_size) = xd_.segment(s.xd_offset, s.xd_size);
    xc_next_.segment(s.xc_offset, s.xc_size) = xc_.segment(s.xc_offset, s.xc_size);
    for (int i = 0; i < s.xa_size; ++i) xa_next_[s.xa_offset + i]->SetFrom(*xa_[s.xa_offset + i]);
  }
  leaf_states_[leaf].unrestricted_ = unrestricted;
}

void Context::Report(EventStatus s, int leaf, EventStatus* status) const {
  if (s.succeeded()) return;
  s.SetSystemIfNone(model_->leaves[leaf].system);
  if (status != nullptr) {
    status->KeepMoreSevere(std::move(s));
  } else if (s.failed()) {
    throw std::runtime_error(fmt::format("system '{}': an event failed: {}", s.system()->PathName(), s.message()));
  }
}

bool Context::RunUpdates(const EventRef* refs, int n, EventStatus* status) {
  ++epoch_;
  touched_.clear();
  bool restart = false;
  for (int i = 0; i < n; ++i) {
    const LeafSlot& s = model_->leaves[refs[i].leaf];
    const EventDeclaration& ev = s.system->events()[refs[i].event];
    if (ev.action == EventAction::kPublish) continue;
    const bool unrestricted = ev.action == EventAction::kUnrestrictedUpdate;
    BeginUpdate(refs[i].leaf, unrestricted);
    Report(ev.update(leaf_contexts_[refs[i].leaf], leaf_states_[refs[i].leaf]), refs[i].leaf, status);
    restart = restart || unrestricted || s.update_restarts_integrator;
  }
  CommitTouched();
  return restart;
}

void Context::RunPublishes(const EventRef* refs, int n, EventStatus* status) const {
  for (int i = 0; i < n; ++i) {
    const EventDeclaration& ev = model_->leaves[refs[i].leaf].system->events()[refs[i].event];
    if (ev.action == EventAction::kPublish) Report(ev.publish(leaf_contexts_[refs[i].leaf]), refs[i].leaf, status);
  }
}

void Context::RunWitnessHandlers(const int* witness_indices, int n, EventStatus* status) {
  ++epoch_;
  touched_.clear();
  for (int i = 0; i < n; ++i) {
    const WitnessRef& w = model_->witnesses[witness_indices[i]];
    const WitnessDeclaration& decl = model_->leaves[w.leaf].system->witnesses()[w.witness];
    if (!decl.handler) continue;
    BeginUpdate(w.leaf, true);
    Report(decl.handler(leaf_contexts_[w.leaf], leaf_states_[w.leaf]), w.leaf, status);
  }
  CommitTouched();
}

// Commits all next states at once: every update of one event set read the same current state.
void Context::CommitTouched() {
  for (int leaf : touched_) {
    const LeafSlot& s = model_->leaves[leaf];
    xd_.segment(s.xd_offset, s.xd_size) = xd_next_.segment(s.xd_offset, s.xd_size);
    xc_.segment(s.xc_offset, s.xc_size) = xc_next_.segment(s.xc_offset, s.xc_size);
    for (int i = 0; i < s.xa_size; ++i) std::swap(xa_[s.xa_offset + i], xa_next_[s.xa_offset + i]);
  }
  if (!touched_.empty()) ++stamp_;
}

void Context::RunInitializationEvents(EventStatus* status) {
  const auto& table = model_->initialization_events;
  if (!table.empty()) RunUpdates(table.data(), static_cast<int>(table.size()), status);
}

}  // namespace palpate
