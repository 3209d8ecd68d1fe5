#include "systems/framework/system.h"

#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/context.h"
#include "systems/framework/diagram.h"

namespace palpate {

System::~System() = default;

void System::set_name(std::string name) {
  if (parent_ != nullptr)
    throw std::logic_error(fmt::format("cannot rename system '{}' to '{}': it is already part of diagram '{}'", name_,
                                       name, parent_->name()));
  name_ = std::move(name);
}

std::string System::PathName() const {
  if (parent_ == nullptr) return name_;
  return parent_->PathName() + "/" + name_;
}

int System::AddInputPort(PortDescription description) {
  for (const auto& p : inputs_)
    if (p.name == description.name)
      throw std::logic_error(fmt::format("system '{}' declares input port '{}' twice", name_, description.name));
  inputs_.push_back(std::move(description));
  return static_cast<int>(inputs_.size()) - 1;
}

int System::AddOutputPort(PortDescription description) {
  for (const auto& p : outputs_)
    if (p.name == description.name)
      throw std::logic_error(fmt::format("system '{}' declares output port '{}' twice", name_, description.name));
  outputs_.push_back(std::move(description));
  return static_cast<int>(outputs_.size()) - 1;
}

void System::ThrowNoSuchPort(const char* direction, const std::string& port_name) const {
  std::string known;
  const auto& list = std::string(direction) == "input" ? inputs_ : outputs_;
  for (const auto& p : list) known += (known.empty() ? "" : ", ") + p.name;
  throw std::out_of_range(fmt::format("system '{}' has no {} port '{}'; its {} ports are: {}", PathName(), direction,
                                      port_name, direction, known.empty() ? "(none)" : known));
}

InputPort System::input(int index) const {
  if (index < 0 || index >= num_input_ports())
    throw std::out_of_range(
        fmt::format("system '{}' has no input port {} (it has {})", PathName(), index, num_input_ports()));
  return InputPort{this, index};
}

InputPort System::input(const std::string& name) const {
  for (int i = 0; i < num_input_ports(); ++i)
    if (inputs_[i].name == name) return InputPort{this, i};
  ThrowNoSuchPort("input", name);
}

OutputPort System::output(int index) const {
  if (index < 0 || index >= num_output_ports())
    throw std::out_of_range(
        fmt::format("system '{}' has no output port {} (it has {})", PathName(), index, num_output_ports()));
  return OutputPort{this, index};
}

OutputPort System::output(const std::string& name) const {
  for (int i = 0; i < num_output_ports(); ++i)
    if (outputs_[i].name == name) return OutputPort{this, i};
  ThrowNoSuchPort("output", name);
}

const PortDescription& System::input_description(int index) const { return inputs_.at(index); }
const PortDescription& System::output_description(int index) const { return outputs_.at(index); }

std::unique_ptr<Context> System::CreateDefaultContext() const {
  std::shared_ptr<const CompiledModel> model;
  if (is_diagram())
    model = static_cast<const Diagram*>(this)->shared_model();
  else
    model = CompiledModel::Compile(*this);
  return std::unique_ptr<Context>(new Context(std::move(model)));
}

// --- Graphviz ------------------------------------------------------------------------------------------------------
namespace {

// One name of a system path, with the characters the ids below use as separators (and DOT's quote and escape)
// written as %XX, so that two different paths never give the same id.
std::string EscapePathComponent(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (c == '%' || c == '/' || c == ':' || c == '"' || c == '\\')
      out += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out;
}

std::string EscapedPath(const System* s) {
  const std::string name = EscapePathComponent(s->name());
  return s->parent() == nullptr ? name : EscapedPath(s->parent()) + "/" + name;
}

// A node's id is its system's path ("exploration/controller/servo"), so that the same diagram always prints the
// same graph (two runs can be diffed); names are unique within a diagram, so paths are unique. The id is unquoted
// here: Quoted() adds DOT's quotes where it is used.
std::string DotId(const System* s) { return EscapedPath(s); }

std::string Quoted(const std::string& id) { return "\"" + id + "\""; }

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

void EmitNode(const System& s, std::ostringstream& os, const std::string& indent);

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// A leaf: an HTML-like table [inputs | name | outputs] with one PORT per port (Graphviz loses edges between record
// nodes inside clusters, so records are not used).
void EmitLeaf(const System& s, std::ostringstream& os, const std::string& indent) {
  os << indent << Quoted(DotId(&s))
     << " [shape=plaintext, label=<<TABLE BORDER=\"0\" CELLBORDER=\"1\" CELLSPACING=\"0\"><TR><TD>"
        "<TABLE BORDER=\"0\" CELLSPACING=\"0\">";
  for (int i = 0; i < s.num_input_ports(); ++i)
    os << "<TR><TD PORT=\"u" << i << "\">" << HtmlEscape(s.input_description(i).name) << "</TD></TR>";
  if (s.num_input_ports() == 0) os << "<TR><TD> </TD></TR>";
  os << "</TABLE></TD><TD><B>" << HtmlEscape(s.name()) << "</B></TD><TD><TABLE BORDER=\"0\" CELLSPACING=\"0\">";
  for (int i = 0; i < s.num_output_ports(); ++i)
    os << "<TR><TD PORT=\"y" << i << "\">" << HtmlEscape(s.output_description(i).name) << "</TD></TR>";
  if (s.num_output_ports() == 0) os << "<TR><TD> </TD></TR>";
  os << "</TABLE></TD></TR></TABLE>>];\n";
}

std::string InputEndpoint(const InputPort& p) {
  if (p.system->is_diagram()) return Quoted(fmt::format("{}:u{}", DotId(p.system), p.index));
  return fmt::format("{}:u{}", Quoted(DotId(p.system)), p.index);
}

std::string OutputEndpoint(const OutputPort& p) {
  if (p.system->is_diagram()) return Quoted(fmt::format("{}:y{}", DotId(p.system), p.index));
  return fmt::format("{}:y{}", Quoted(DotId(p.system)), p.index);
}

void EmitDiagram(const Diagram& d, std::ostringstream& os, const std::string& indent) {
  os << indent << "subgraph " << Quoted("cluster_" + DotId(&d)) << " {\n";
  const std::string in = indent + "  ";
  os << in << "label=\"" << Escape(d.name()) << "\";\n";
  for (int i = 0; i < d.num_input_ports(); ++i)
    os << in << Quoted(fmt::format("{}:u{}", DotId(&d), i)) << " [shape=cds, label=\""
       << Escape(d.input_description(i).name) << "\"];\n";
  for (int i = 0; i < d.num_output_ports(); ++i)
    os << in << Quoted(fmt::format("{}:y{}", DotId(&d), i)) << " [shape=cds, label=\""
       << Escape(d.output_description(i).name) << "\"];\n";
  for (int i = 0; i < d.num_subsystems(); ++i) EmitNode(d.subsystem(i), os, in);
  for (const auto& c : d.connections()) os << in << OutputEndpoint(c.from) << " -> " << InputEndpoint(c.to) << ";\n";
  for (int i = 0; i < static_cast<int>(d.exported_inputs().size()); ++i)
    for (const auto& p : d.exported_inputs()[i])
      os << in << Quoted(fmt::format("{}:u{}", DotId(&d), i)) << " -> " << InputEndpoint(p) << ";\n";
  for (int i = 0; i < static_cast<int>(d.exported_outputs().size()); ++i)
    os << in << OutputEndpoint(d.exported_outputs()[i]) << " -> " << Quoted(fmt::format("{}:y{}", DotId(&d), i))
       << ";\n";
  os << indent << "}\n";
}

void EmitNode(const System& s, std::ostringstream& os, const std::string& indent) {
  if (s.is_diagram())
    EmitDiagram(static_cast<const Diagram&>(s), os, indent);
  else
    EmitLeaf(s, os, indent);
}

}  // namespace

std::string System::GetGraphvizString() const {
  std::ostringstream os;
  os << "digraph palpate {\n  rankdir=LR;\n  compound=true;\n";
  EmitNode(*this, os, "  ");
  os << "}\n";
  return os.str();
}

}  // namespace palpate
