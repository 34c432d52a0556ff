// Move-only owners of Cyclone entities and QoS objects.
#pragma once

#include <dds/dds.h>

#include <utility>

namespace mitori::mesh {

// Owns one dds_entity_t and deletes it (and with it the entity's children) on destruction.
// Deleting an entity whose parent is already gone is harmless: Cyclone reports it as bad
// handle, which is ignored here because destructors cannot report.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  ~Entity() { reset(); }

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset() {
    if (handle_ > 0) static_cast<void>(dds_delete(handle_));
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

// Owns a dds_qos_t.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  explicit Qos(dds_qos_t* adopt) : qos_(adopt) {}
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
  Qos& operator=(Qos&& other) noexcept {
    if (this != &other) {
      if (qos_ != nullptr) dds_delete_qos(qos_);
      qos_ = std::exchange(other.qos_, nullptr);
    }
    return *this;
  }
  ~Qos() {
    if (qos_ != nullptr) dds_delete_qos(qos_);
  }

  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

}  // namespace mitori::mesh
