#pragma once
// Type-erased values for abstract ports, abstract state and cache entries (Drake's AbstractValue, without the
// scalar-type machinery). Copying a Value<T> into another of the same T allocates nothing unless T itself does.

#include <memory>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>

namespace palpate {

/// The readable name of a C++ type, for error messages ("palpate::BioTacFrame").
std::string DemangledTypeName(const std::type_info& info);

template <typename T>
std::string TypeName() {
  return DemangledTypeName(typeid(T));
}

class AbstractValue {
 public:
  virtual ~AbstractValue() = default;
  virtual std::unique_ptr<AbstractValue> Clone() const = 0;
  /// Assigns other's value to this one; both must hold the same type (checked: throws std::logic_error).
  virtual void SetFrom(const AbstractValue& other) = 0;
  virtual std::type_index type() const = 0;
  virtual std::string type_name() const = 0;

  template <typename T>
  const T& get() const;
  template <typename T>
  T& get_mutable();
};

template <typename T>
class Value final : public AbstractValue {
 public:
  Value() = default;
  explicit Value(T value) : value_(std::move(value)) {}
  std::unique_ptr<AbstractValue> Clone() const override { return std::make_unique<Value<T>>(value_); }
  void SetFrom(const AbstractValue& other) override;
  std::type_index type() const override { return std::type_index(typeid(T)); }
  std::string type_name() const override { return TypeName<T>(); }
  const T& value() const { return value_; }
  T& mutable_value() { return value_; }

 private:
  T value_{};
};

/// Throws std::logic_error: "expected T, got U" (where: what was being read).
[[noreturn]] void ThrowAbstractTypeMismatch(const std::string& expected, const std::string& actual);

template <typename T>
void Value<T>::SetFrom(const AbstractValue& other) {
  if (other.type() != type()) ThrowAbstractTypeMismatch(TypeName<T>(), other.type_name());
  value_ = static_cast<const Value<T>&>(other).value_;
}

template <typename T>
const T& AbstractValue::get() const {
  if (type() != std::type_index(typeid(T))) ThrowAbstractTypeMismatch(TypeName<T>(), type_name());
  return static_cast<const Value<T>*>(this)->value();
}

template <typename T>
T& AbstractValue::get_mutable() {
  if (type() != std::type_index(typeid(T))) ThrowAbstractTypeMismatch(TypeName<T>(), type_name());
  return static_cast<Value<T>*>(this)->mutable_value();
}

}  // namespace palpate
