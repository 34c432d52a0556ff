// Everything that needs Cyclone's internal dds/ddsi headers lives in this one file: the
// TypeObject walk, the type blobs and the raw-CDR sertype used to write samples of types known
// only from a recording. Cyclone 0.10.2 has no public API for these (dds_get_entity_sertype and
// the dynamic type builder arrive in 0.11), so when Cyclone moves, only this file moves.
#include "mitori/mesh/dynamic.hpp"
#include "mitori/mesh/discovery.hpp"

#include "mitori/dyntype/cdr.hpp"

#include <dds/dds.h>
// The ddsi headers are not self-contained; this order compiles.
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/ddsi_typelib.h>
#include <dds/ddsi/ddsi_xt_impl.h>
#include <dds/ddsi/ddsi_xt_typeinfo.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>
#include <dds/ddsi/q_protocol.h>
#include <dds/ddsi/q_radmin.h>
#include <dds/ddsrt/md5.h>
#include <dds/ddsrt/mh3.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <map>
#include <optional>
#include <thread>
#include <utility>

namespace mitori::mesh {
namespace {

using Clock = std::chrono::steady_clock;

dds_duration_t remaining_ns(Clock::time_point deadline) {
  const auto left = deadline - Clock::now();
  return left.count() > 0 ? std::chrono::duration_cast<std::chrono::nanoseconds>(left).count() : 0;
}

// Cyclone asks its peers for a type only once some endpoint has referenced it, and answers
// PRECONDITION_NOT_MET at once until then: the call is retried within the caller's budget.
template <class Call>
dds_return_t retry_until_known(Clock::time_point deadline, Call&& call) {
  for (;;) {
    const dds_return_t rc = call(remaining_ns(deadline));
    if (rc != DDS_RETCODE_PRECONDITION_NOT_MET || remaining_ns(deadline) == 0) return rc;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::vector<std::byte> copy_blob(const unsigned char* data, uint32_t size) {
  std::vector<std::byte> out(size);
  if (size > 0) std::memcpy(out.data(), data, size);
  return out;
}

// ---------------------------------------------------------------------------------------------
// TypeObject -> dyn::Type

class TypeWalker {
 public:
  TypeWalker(dds_entity_t entity, Clock::time_point deadline) : entity_(entity), deadline_(deadline) {}

  dyn::TypeRef walk(const DDS_XTypes_TypeIdentifier& id, const std::string& where) {
    switch (id._d) {
      case DDS_XTypes_TK_BOOLEAN: return dyn::primitive(dyn::Kind::Bool);
      case DDS_XTypes_TK_BYTE: return dyn::primitive(dyn::Kind::Octet);
      case DDS_XTypes_TK_INT16: return dyn::primitive(dyn::Kind::Int16);
      case DDS_XTypes_TK_INT32: return dyn::primitive(dyn::Kind::Int32);
      case DDS_XTypes_TK_INT64: return dyn::primitive(dyn::Kind::Int64);
      case DDS_XTypes_TK_UINT16: return dyn::primitive(dyn::Kind::UInt16);
      case DDS_XTypes_TK_UINT32: return dyn::primitive(dyn::Kind::UInt32);
      case DDS_XTypes_TK_UINT64: return dyn::primitive(dyn::Kind::UInt64);
      case DDS_XTypes_TK_FLOAT32: return dyn::primitive(dyn::Kind::Float32);
      case DDS_XTypes_TK_FLOAT64: return dyn::primitive(dyn::Kind::Float64);
      case DDS_XTypes_TK_CHAR8: return dyn::primitive(dyn::Kind::Char8);
      // XTypes 1.3 adds int8/uint8 as TK 0x0C/0x0D; idlc 0.10.2 writes them so.
      case 0x0C: return dyn::primitive(dyn::Kind::Int8);
      case 0x0D: return dyn::primitive(dyn::Kind::UInt8);
      case DDS_XTypes_TI_STRING8_SMALL: return dyn::string_type(id._u.string_sdefn.bound);
      case DDS_XTypes_TI_STRING8_LARGE: return dyn::string_type(id._u.string_ldefn.bound);
      case DDS_XTypes_TI_PLAIN_SEQUENCE_SMALL:
        return dyn::sequence_of(walk(*id._u.seq_sdefn.element_identifier, where + "[]"), id._u.seq_sdefn.bound);
      case DDS_XTypes_TI_PLAIN_SEQUENCE_LARGE:
        return dyn::sequence_of(walk(*id._u.seq_ldefn.element_identifier, where + "[]"), id._u.seq_ldefn.bound);
      case DDS_XTypes_TI_PLAIN_ARRAY_SMALL: {
        std::vector<uint32_t> dims;
        const auto& b = id._u.array_sdefn.array_bound_seq;
        for (uint32_t i = 0; i < b._length; ++i) dims.push_back(b._buffer[i]);
        return dyn::array_of(walk(*id._u.array_sdefn.element_identifier, where + "[]"), dims);
      }
      case DDS_XTypes_TI_PLAIN_ARRAY_LARGE: {
        std::vector<uint32_t> dims;
        const auto& b = id._u.array_ldefn.array_bound_seq;
        for (uint32_t i = 0; i < b._length; ++i) dims.push_back(b._buffer[i]);
        return dyn::array_of(walk(*id._u.array_ldefn.element_identifier, where + "[]"), dims);
      }
      case DDS_XTypes_EK_COMPLETE: return complete(id, where);
      case DDS_XTypes_EK_MINIMAL: throw SetupError(where + ": the peer offers only a MINIMAL type (no member names)");
      default:
        throw SetupError(where + ": type identifier kind " + std::to_string(id._d) +
                         " (wide strings, maps, unions, bitsets, float128) is not supported");
    }
  }

 private:
  dyn::TypeRef complete(const DDS_XTypes_TypeIdentifier& id, const std::string& where) {
    std::string hash(reinterpret_cast<const char*>(id._u.equivalence_hash), sizeof(id._u.equivalence_hash));
    if (auto it = cache_.find(hash); it != cache_.end()) return it->second;
    dds_typeobj_t* obj = nullptr;
    const dds_return_t rc = retry_until_known(deadline_, [&](dds_duration_t left) {
      return dds_get_typeobj(entity_, reinterpret_cast<const dds_typeid_t*>(&id), left, &obj);
    });
    if (rc < 0 || obj == nullptr) throw SetupError(where + ": type object not available (" + dds_strretcode(rc) + ")");
    std::shared_ptr<dds_typeobj_t> owner(obj, [](dds_typeobj_t* o) { dds_free_typeobj(o); });
    if (obj->x._d != DDS_XTypes_EK_COMPLETE) throw SetupError(where + ": the type object is not a COMPLETE one");
    const auto& c = obj->x._u.complete;
    dyn::TypeRef out;
    switch (c._d) {
      case DDS_XTypes_TK_STRUCTURE: out = structure(c._u.struct_type, where); break;
      case DDS_XTypes_TK_ENUM: out = enumeration(c._u.enumerated_type); break;
      case DDS_XTypes_TK_ALIAS: out = walk(c._u.alias_type.body.common.related_type, where); break;
      case DDS_XTypes_TK_SEQUENCE:
        out = dyn::sequence_of(walk(c._u.sequence_type.element.common.type, where + "[]"),
                               c._u.sequence_type.header.common.bound);
        break;
      case DDS_XTypes_TK_ARRAY: {
        std::vector<uint32_t> dims;
        const auto& b = c._u.array_type.header.common.bound_seq;
        for (uint32_t i = 0; i < b._length; ++i) dims.push_back(b._buffer[i]);
        out = dyn::array_of(walk(c._u.array_type.element.common.type, where + "[]"), dims);
        break;
      }
      default:
        throw SetupError(where + ": type kind " + std::to_string(c._d) +
                         " (unions, bitmasks, bitsets, maps) is not supported");
    }
    cache_.emplace(hash, out);
    return out;
  }

  dyn::TypeRef structure(const DDS_XTypes_CompleteStructType& s, const std::string& where) {
    auto t = std::make_shared<dyn::Type>();
    t->kind = dyn::Kind::Struct;
    t->name = s.header.detail.type_name;
    const auto flags = s.struct_flags;
    t->extensibility = (flags & DDS_XTypes_IS_MUTABLE) != 0      ? dyn::Extensibility::Mutable
                       : (flags & DDS_XTypes_IS_APPENDABLE) != 0 ? dyn::Extensibility::Appendable
                                                                 : dyn::Extensibility::Final;
    // Inheritance flattens: base members come first on the wire.
    if (s.header.base_type._d != DDS_XTypes_TK_NONE) {
      auto base = walk(s.header.base_type, where + " (base)");
      if (base->kind != dyn::Kind::Struct) throw SetupError(where + ": base type is not a struct");
      t->members = base->members;
    }
    for (uint32_t i = 0; i < s.member_seq._length; ++i) {
      const auto& m = s.member_seq._buffer[i];
      dyn::Member member;
      member.name = m.detail.name;
      member.key = (m.common.member_flags & DDS_XTypes_IS_KEY) != 0;
      member.optional = (m.common.member_flags & DDS_XTypes_IS_OPTIONAL) != 0;
      member.id = m.common.member_id;
      member.type = walk(m.common.member_type_id, where + "." + member.name);
      t->members.push_back(std::move(member));
    }
    return t;
  }

  static dyn::TypeRef enumeration(const DDS_XTypes_CompleteEnumeratedType& e) {
    auto t = std::make_shared<dyn::Type>();
    t->kind = dyn::Kind::Enum;
    t->name = e.header.detail.type_name;
    t->bit_bound = e.header.common.bit_bound;
    for (uint32_t i = 0; i < e.literal_seq._length; ++i) {
      const auto& l = e.literal_seq._buffer[i];
      t->enumerators.push_back({l.detail.name, l.common.value});
    }
    return t;
  }

  dds_entity_t entity_;
  Clock::time_point deadline_;
  std::map<std::string, dyn::TypeRef> cache_;
};

// ---------------------------------------------------------------------------------------------
// The raw-CDR sertype: a serdata is the serialized sample as it came, encapsulation included.

struct RawSertype {
  ddsi_sertype c;
  std::vector<std::byte> type_information;
  std::vector<std::byte> type_mapping;
  // Where the type is known, samples are told apart by its key members (dyntype walks the
  // bytes), so keep-last history, instances and ownership are per key as with a typed
  // endpoint; without it every sample is one instance.
  std::optional<dyn::InstanceKey> key;
};

// The bytes are left uninitialised when allocated: a 600 KB frame is written once, by the
// copy from the receive buffers, not zeroed first.
struct RawBytes {
  std::unique_ptr<std::byte[]> data;
  size_t length = 0;
  void resize(size_t n) {
    if (n > length || !data) data.reset(new std::byte[std::max<size_t>(n, 1)]);
    length = n;
  }
  size_t size() const { return length; }
  std::byte* begin() { return data.get(); }
  const std::byte* begin() const { return data.get(); }
};

// A large received sample left where Cyclone received it: the fragments, and a reference to
// each receive message (nn_rmsg) they lie in, which keeps that memory from being reused. Any
// thread may drop the last reference (Cyclone's delivery threads do the same).
struct ReceivedPieces {
  std::vector<std::span<const std::byte>> pieces;
  std::vector<nn_rmsg*> messages;

  ReceivedPieces() = default;
  ReceivedPieces(const ReceivedPieces&) = delete;
  ReceivedPieces& operator=(const ReceivedPieces&) = delete;
  ~ReceivedPieces() { release(); }
  void hold(nn_rmsg* m) {
    if (!messages.empty() && messages.back() == m) return;
    // The delivery calling from_ser holds a reference, so the count cannot reach 0 meanwhile.
    ddsrt_atomic_inc32(&m->refcount);
    messages.push_back(m);
  }
  void release() {
    for (nn_rmsg* m : messages) {
      if (ddsrt_atomic_dec32_ov(&m->refcount) == 1) nn_rmsg_free(m);
    }
    messages.clear();
    pieces.clear();
  }
};

struct RawSerdata {
  ddsi_serdata c;
  RawBytes bytes;           // the sample, unless it is kept in `received`
  ReceivedPieces received;  // a large received sample (kKeptInPiecesMinBytes)
  size_t size = 0;
  std::string key;           // dyn::InstanceKey's text; empty without a known type
  uint64_t arrival = 0;      // RawSampleInfo::arrival
  int64_t reception_ns = 0;  // RawSampleInfo::reception_timestamp_ns

  bool in_pieces() const { return !received.pieces.empty(); }
  // Copies bytes [off, off + n) out, wherever they are.
  void copy_out(size_t off, size_t n, void* to) const {
    auto* out = static_cast<std::byte*>(to);
    if (!in_pieces()) {
      std::memcpy(out, bytes.begin() + off, n);
      return;
    }
    size_t at = 0;
    for (const auto& p : received.pieces) {
      if (n == 0) break;
      if (off < at + p.size()) {
        const size_t from = off > at ? off - at : 0;
        const size_t k = std::min(p.size() - from, n);
        std::memcpy(out, p.data() + from, k);
        out += k;
        off += k;
        n -= k;
      }
      at += p.size();
    }
  }
};

// What dds_write/dds_take would see for this sertype; mitori never uses them that way, but
// Cyclone may allocate samples through the ops, so they are well-defined.
struct RawCdrSample {
  void* data;
  uint32_t size;
};

const RawSertype* raw_type(const ddsi_sertype* t) { return reinterpret_cast<const RawSertype*>(t); }
RawSerdata* raw_data(ddsi_serdata* d) { return reinterpret_cast<RawSerdata*>(d); }
const RawSerdata* raw_data(const ddsi_serdata* d) { return reinterpret_cast<const RawSerdata*>(d); }

ddsi_sertype_cdr_data cdr_data(const std::vector<std::byte>& blob) {
  ddsi_sertype_cdr_data d;
  d.sz = static_cast<uint32_t>(blob.size());
  d.data = reinterpret_cast<unsigned char*>(const_cast<std::byte*>(blob.data()));
  return d;
}

RawSerdata* new_serdata(const ddsi_sertype* type, ddsi_serdata_kind kind) {
  auto* d = new RawSerdata();
  ddsi_serdata_init(&d->c, type, kind);
  d->c.hash = type->serdata_basehash;
  return d;
}

uint32_t key_hash(const std::string& key) { return ddsrt_mh3(key.data(), key.size(), 0); }

// Called once the bytes are in. A payload the key cannot be read from (damaged, or a key-only
// form this reading does not follow) joins the keyless instance rather than being refused.
ddsi_serdata* with_key(RawSerdata* d) {
  static std::atomic<uint64_t> arrivals{0};
  d->arrival = ++arrivals;
  d->reception_ns = dds_time();
  const auto& key = raw_type(d->c.type)->key;
  if (!key || d->c.kind == SDK_EMPTY) return &d->c;
  std::optional<std::string> text;
  if (d->in_pieces()) {
    thread_local std::vector<std::byte> head;
    text = read_from_head(d->received.pieces, head, [&](std::span<const std::byte> b) { return key->read(b); });
  } else {
    text = key->read(std::span<const std::byte>(d->bytes.begin(), d->bytes.size()), d->c.kind == SDK_KEY);
  }
  if (text) d->key = std::move(*text);
  d->c.hash = key_hash(d->key) ^ d->c.type->serdata_basehash;
  return &d->c;
}

extern const ddsi_serdata_ops kRawSerdataOps;

bool raw_eqkey(const ddsi_serdata* a, const ddsi_serdata* b) { return raw_data(a)->key == raw_data(b)->key; }
uint32_t raw_get_size(const ddsi_serdata* d) { return static_cast<uint32_t>(raw_data(d)->size); }
// Received data arrives as a chain of fragments that may overlap; each byte is taken once,
// copied for a small sample, referred to in place for a large one.
ddsi_serdata* raw_from_ser(const ddsi_sertype* type, ddsi_serdata_kind kind, const struct nn_rdata* fragchain,
                           size_t size) {
  auto* d = new_serdata(type, kind);
  const bool in_pieces = kind == SDK_DATA && size >= kKeptInPiecesMinBytes;
  if (!in_pieces) d->bytes.resize(size);
  uint32_t off = 0;
  for (; fragchain != nullptr; fragchain = fragchain->nextfrag) {
    if (fragchain->maxp1 <= off) continue;
    const unsigned char* payload = NN_RMSG_PAYLOADOFF(fragchain->rmsg, NN_RDATA_PAYLOAD_OFF(fragchain));
    const uint32_t end = std::min<uint32_t>(fragchain->maxp1, static_cast<uint32_t>(size));
    if (end > off) {
      const unsigned char* from = payload + (off - fragchain->min);
      if (in_pieces) {
        d->received.hold(fragchain->rmsg);
        d->received.pieces.emplace_back(reinterpret_cast<const std::byte*>(from), end - off);
      } else {
        std::memcpy(d->bytes.begin() + off, from, end - off);
      }
    }
    off = std::max(off, end);
  }
  if (!in_pieces) d->bytes.resize(off);
  d->size = off;
  return with_key(d);
}
ddsi_serdata* raw_from_ser_iov(const ddsi_sertype* type, ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov,
                               const ddsrt_iovec_t* iov, size_t size) {
  auto* d = new_serdata(type, kind);
  d->bytes.resize(size);
  size_t at = 0;
  for (ddsrt_msg_iovlen_t i = 0; i < niov && at < size; ++i) {
    const size_t n = std::min(static_cast<size_t>(iov[i].iov_len), size - at);
    std::memcpy(d->bytes.begin() + at, iov[i].iov_base, n);
    at += n;
  }
  d->size = size;
  return with_key(d);
}
ddsi_serdata* raw_from_keyhash(const ddsi_sertype* type, const ddsi_keyhash*) { return &new_serdata(type, SDK_KEY)->c; }
ddsi_serdata* raw_from_sample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample) {
  const auto* s = static_cast<const RawCdrSample*>(sample);
  auto* d = new_serdata(type, kind);
  d->bytes.resize(s->size);
  if (s->size > 0) std::memcpy(d->bytes.begin(), s->data, s->size);
  d->size = s->size;
  return with_key(d);
}
void raw_to_ser(const ddsi_serdata* d, size_t off, size_t sz, void* buf) { raw_data(d)->copy_out(off, sz, buf); }
// A sample kept in pieces lends a copy of the range, in a serdata of its own that the unref
// frees (Cyclone asks this only of samples it sends, which are never received ones).
ddsi_serdata* raw_to_ser_ref(const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  const auto* r = raw_data(d);
  if (!r->in_pieces()) {
    ref->iov_base = const_cast<std::byte*>(r->bytes.begin() + off);
    return ddsi_serdata_ref(d);
  }
  auto* copy = new_serdata(d->type, d->kind);
  copy->bytes.resize(sz);
  copy->size = sz;
  r->copy_out(off, sz, copy->bytes.begin());
  ref->iov_base = copy->bytes.begin();
  return &copy->c;
}
void raw_to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }
bool raw_to_sample(const ddsi_serdata* d, void* sample, void**, void*) {
  auto* s = static_cast<RawCdrSample*>(sample);
  const auto* r = raw_data(d);
  void* copy = dds_realloc(s->data, std::max<size_t>(r->size, 1));
  r->copy_out(0, r->size, copy);
  s->data = copy;
  s->size = static_cast<uint32_t>(r->size);
  return true;
}
// The instance map keeps untyped serdatas and compares them with typed ones: the key and its
// hash go along.
ddsi_serdata* raw_to_untyped(const ddsi_serdata* d) {
  auto* u = new_serdata(d->type, SDK_KEY);
  u->key = raw_data(d)->key;
  u->c.hash = d->hash;
  u->c.type = nullptr;
  return &u->c;
}
bool raw_untyped_to_sample(const ddsi_sertype*, const ddsi_serdata*, void* sample, void**, void*) {
  auto* s = static_cast<RawCdrSample*>(sample);
  s->size = 0;
  return true;
}
void raw_free(ddsi_serdata* d) { delete raw_data(d); }
size_t raw_print(const ddsi_sertype*, const ddsi_serdata* d, char* buf, size_t size) {
  const int n = std::snprintf(buf, size, "(%zu bytes of CDR)", raw_data(d)->size);
  return n < 0 ? 0 : static_cast<size_t>(n);
}
// Not the XTypes keyhash (that needs the key's big-endian XCDR2 form): a digest of the key text,
// distinct per instance, which is all Cyclone 0.10.2 asks of it (receivers key by the payload).
void raw_get_keyhash(const ddsi_serdata* d, ddsi_keyhash* buf, bool) {
  std::memset(buf->value, 0, sizeof(buf->value));
  const auto& key = raw_data(d)->key;
  if (key.empty()) return;
  ddsrt_md5_state_t md5;
  ddsrt_md5_init(&md5);
  ddsrt_md5_append(&md5, reinterpret_cast<const ddsrt_md5_byte_t*>(key.data()), static_cast<unsigned>(key.size()));
  ddsrt_md5_finish(&md5, reinterpret_cast<ddsrt_md5_byte_t*>(buf->value));
}

const ddsi_serdata_ops kRawSerdataOps = {
    raw_eqkey,  raw_get_size,   raw_from_ser,     raw_from_ser_iov, raw_from_keyhash, raw_from_sample,
    raw_to_ser, raw_to_ser_ref, raw_to_ser_unref, raw_to_sample,    raw_to_untyped,   raw_untyped_to_sample,
    raw_free,   raw_print,      raw_get_keyhash,
#ifdef DDS_HAS_SHM
    nullptr,    nullptr,
#endif
};

void raw_type_free(ddsi_sertype* t) {
  ddsi_sertype_fini(t);
  delete reinterpret_cast<RawSertype*>(t);
}
void raw_zero_samples(const ddsi_sertype*, void* samples, size_t count) {
  std::memset(samples, 0, sizeof(RawCdrSample) * count);
}
void raw_realloc_samples(void** ptrs, const ddsi_sertype*, void* old, size_t oldcount, size_t count) {
  auto* fresh = static_cast<RawCdrSample*>(dds_realloc(old, sizeof(RawCdrSample) * count));
  if (count > oldcount) std::memset(fresh + oldcount, 0, sizeof(RawCdrSample) * (count - oldcount));
  for (size_t i = 0; i < count; ++i) ptrs[i] = &fresh[i];
}
void raw_free_samples(const ddsi_sertype*, void** ptrs, size_t count, dds_free_op_t op) {
  if (count == 0) return;
  auto* first = static_cast<RawCdrSample*>(ptrs[0]);
  for (size_t i = 0; i < count; ++i) {
    auto* s = static_cast<RawCdrSample*>(ptrs[i]);
    dds_free(s->data);
    s->data = nullptr;
  }
  if ((op & DDS_FREE_ALL_BIT) != 0) dds_free(first);
}
// A sertype that keys samples is not interchangeable with one that does not.
bool raw_type_equal(const ddsi_sertype* a, const ddsi_sertype* b) {
  return std::strcmp(a->type_name, b->type_name) == 0 &&
         raw_type(a)->type_information == raw_type(b)->type_information &&
         raw_type(a)->key.has_value() == raw_type(b)->key.has_value() &&
         (!raw_type(a)->key || dyn::equal(*raw_type(a)->key->type(), *raw_type(b)->key->type()));
}
uint32_t raw_type_hash(const ddsi_sertype* t) {
  return static_cast<uint32_t>(std::hash<std::string_view>{}(t->type_name));
}
ddsi_typeinfo_t* raw_type_info(const ddsi_sertype* t) {
  const auto& blob = raw_type(t)->type_information;
  if (blob.empty()) return nullptr;
  const auto d = cdr_data(blob);
  return ddsi_typeinfo_deser(&d);
}
ddsi_typemap_t* raw_type_map(const ddsi_sertype* t) {
  const auto& blob = raw_type(t)->type_mapping;
  if (blob.empty()) return nullptr;
  const auto d = cdr_data(blob);
  return ddsi_typemap_deser(&d);
}
ddsi_typeid_t* raw_type_id(const ddsi_sertype* t, ddsi_typeid_kind_t kind) {
  ddsi_typeinfo_t* info = raw_type_info(t);
  if (info == nullptr) return nullptr;
  ddsi_typeid_t* id = ddsi_typeinfo_typeid(info, kind);
  ddsi_typeinfo_fini(info);
  dds_free(info);
  return id;
}

const ddsi_sertype_ops kRawSertypeOps = {
    ddsi_sertype_v0,  nullptr,        raw_type_free, raw_zero_samples, raw_realloc_samples,
    raw_free_samples, raw_type_equal, raw_type_hash, raw_type_id,      raw_type_map,
    raw_type_info,    nullptr,        nullptr,       nullptr,
};

}  // namespace

// -----------------------------------------------------------------------------------------------

namespace {

bool blobs_decode(const std::vector<std::byte>& type_information, const std::vector<std::byte>& type_mapping) {
  if (type_information.empty() || type_mapping.empty()) return false;
  const auto ti = cdr_data(type_information);
  const auto tm = cdr_data(type_mapping);
  ddsi_typeinfo_t* info = ddsi_typeinfo_deser(&ti);
  ddsi_typemap_t* map = ddsi_typemap_deser(&tm);
  const bool ok = info != nullptr && map != nullptr && ddsi_typeinfo_valid(info);
  if (info != nullptr) {
    ddsi_typeinfo_fini(info);
    dds_free(info);
  }
  if (map != nullptr) {
    ddsi_typemap_fini(map);
    dds_free(map);
  }
  return ok;
}

// Creates a topic on a raw-CDR sertype. Cyclone may swap in an equal sertype it already has;
// the one in use is returned.
std::pair<Entity, ddsi_sertype*> raw_topic(const Participant& participant, const std::string& topic,
                                           const std::string& type_name, bool keyed,
                                           const std::vector<std::byte>& type_information,
                                           const std::vector<std::byte>& type_mapping,
                                           const dyn::TypeRef& key_type = nullptr) {
  auto* st = new RawSertype();
  if (keyed) st->key = dyn::InstanceKey::compile(key_type);
  // A type information without a usable type mapping crashes 0.10.2 in ddsi_typemap_typeobj,
  // and recorded blobs may be damaged: both are attached only if both decode.
  if (blobs_decode(type_information, type_mapping)) {
    st->type_information = type_information;
    st->type_mapping = type_mapping;
  }
  ddsi_sertype_init(&st->c, type_name.c_str(), &kRawSertypeOps, &kRawSerdataOps, !keyed);
  ddsi_sertype* generic = &st->c;
  const dds_entity_t t =
      dds_create_topic_sertype(participant.handle(), topic.c_str(), &generic, nullptr, nullptr, nullptr);
  // On failure the sertype is not freed here: some of Cyclone's error paths have already
  // dropped (and possibly freed) it, and the caller cannot tell which. A leak is the safe side.
  if (t < 0) throw DdsError("dds_create_topic_sertype(" + topic + ")", t);
  return {Entity(t), generic};
}

// The domain's type library, reached through a sertype registered in it: 0.10.2 offers no
// public way from an entity to its domain.
struct TypeLibrary {
  Entity topic;
  ddsi_domaingv* gv;
  explicit TypeLibrary(const Participant& participant) {
    auto [t, st] = raw_topic(participant, "mitori/__typelib", "mitori::__typelib", false, {}, {});
    topic = std::move(t);
    gv = static_cast<ddsi_domaingv*>(ddsrt_atomic_ldvoidp(&st->gv));
  }
};

std::vector<std::byte> serialize_typeinfo(const dds_typeinfo_t* info) {
  // Cyclone's own serializer, driven by the TypeInformation descriptor (what idlc emits too).
  ddsi_sertype_default st;
  std::memset(&st, 0, sizeof st);
  const auto& d = DDS_XTypes_TypeInformation_desc;
  st.type.size = d.m_size;
  st.type.align = d.m_align;
  st.type.flagset = d.m_flagset;
  st.type.ops.nops = dds_stream_countops(d.m_ops, d.m_nkeys, d.m_keys);
  st.type.ops.ops = const_cast<uint32_t*>(d.m_ops);
  dds_ostreamLE_t os;
  dds_ostreamLE_init(&os, 0, CDR_ENC_VERSION_2);
  if (!dds_stream_write_sampleLE(&os, &info->x, &st)) {
    dds_ostream_fini(&os.x);
    throw SetupError("cannot serialize the type information");
  }
  auto out = copy_blob(os.x.m_buffer, os.x.m_index);
  dds_ostream_fini(&os.x);
  return out;
}

bool has_key(const dyn::Type& t) {
  return std::any_of(t.members.begin(), t.members.end(), [](const dyn::Member& m) { return m.key; });
}

}  // namespace

std::shared_ptr<const DynamicType> DynamicType::resolve(const Participant& participant, const dds_typeinfo_t* type_info,
                                                        std::chrono::nanoseconds timeout) {
  if (type_info == nullptr) throw SetupError("the writer advertises no type information (built with idlc -t?)");
  const auto deadline = Clock::now() + timeout;
  const ddsi_typeid_t* complete = ddsi_typeinfo_complete_typeid(type_info);
  if (complete == nullptr) throw SetupError("no COMPLETE type id in the type information");
  std::shared_ptr<DynamicType> t(new DynamicType());
  TypeWalker walker(participant.handle(), deadline);
  t->type_ = walker.walk(complete->x, "type");
  t->blobs_.type_name = t->type_->name;
  t->blobs_.keyed = has_key(*t->type_);
  t->blobs_.type_information = serialize_typeinfo(type_info);
  // The type and every type it depends on, as the type map a writer needs to advertise it.
  TypeLibrary lib(participant);
  ddsi_type* resolved = nullptr;
  dds_return_t rc = retry_until_known(deadline, [&](dds_duration_t left) {
    return ddsi_wait_for_type_resolved(lib.gv, complete, left, &resolved, DDSI_TYPE_INCLUDE_DEPS,
                                       DDSI_TYPE_SEND_REQUEST);
  });
  if (rc != DDS_RETCODE_OK || resolved == nullptr)
    throw SetupError(t->blobs_.type_name + ": dependencies not resolved (" + dds_strretcode(rc) + ")");
  unsigned char* data = nullptr;
  uint32_t size = 0;
  rc = ddsi_type_get_typemap_ser(lib.gv, resolved, &data, &size);
  ddsi_type_unref(lib.gv, resolved);
  if (rc != DDS_RETCODE_OK) throw SetupError(t->blobs_.type_name + ": no type map (" + dds_strretcode(rc) + ")");
  t->blobs_.type_mapping = copy_blob(data, size);
  dds_free(data);
  return t;
}

std::shared_ptr<const DynamicType> DynamicType::from_blobs(const Participant& participant, const TypeBlobs& blobs,
                                                           std::chrono::nanoseconds timeout) {
  if (blobs.type_information.empty()) throw SetupError(blobs.type_name + ": no type information recorded");
  const auto d = cdr_data(blobs.type_information);
  ddsi_typeinfo_t* info = ddsi_typeinfo_deser(&d);
  if (info == nullptr) throw SetupError(blobs.type_name + ": malformed type information");
  const auto owner = copy_type_info(info);
  ddsi_typeinfo_fini(info);
  dds_free(info);
  return resolve(participant, owner.get(), timeout);
}

std::shared_ptr<const DynamicType> DynamicType::of_descriptor(const Participant& participant,
                                                              const dds_topic_descriptor_t& descriptor) {
  const auto blobs = blobs_of(descriptor);
  // The blobs enter the domain's type library with a topic of their own (never written or read,
  // and no topic discovery runs), so the type resolves here without asking a peer.
  std::string private_name = "mitori/__typelib/" + blobs.type_name;
  std::replace(private_name.begin(), private_name.end(), ':', '_');
  const auto registered =
      raw_topic(participant, private_name, blobs.type_name, blobs.keyed, blobs.type_information, blobs.type_mapping);
  return from_blobs(participant, blobs, std::chrono::seconds(2));
}

TypeBlobs DynamicType::blobs_of(const dds_topic_descriptor_t& descriptor) {
  TypeBlobs b;
  b.type_name = descriptor.m_typename;
  b.keyed = descriptor.m_nkeys > 0;
  b.type_information = copy_blob(descriptor.type_information.data, descriptor.type_information.sz);
  b.type_mapping = copy_blob(descriptor.type_mapping.data, descriptor.type_mapping.sz);
  return b;
}

RawReader::RawReader(const Participant& participant, const std::string& type_name, bool keyed, const std::string& topic,
                     const Qos& qos, const dyn::TypeRef& type)
    : topic_name_(topic) {
  auto [t, st] = raw_topic(participant, topic, type_name, keyed, {}, {}, type);
  topic_ = std::move(t);
  reader_ = Entity(MITORI_DDS(dds_create_reader(participant.handle(), topic_.get(), qos.get(), nullptr)));
  MITORI_DDS(dds_set_status_mask(reader_.get(), kReaderStatusMask));
}

size_t RawReader::take(const std::function<void(std::span<const std::byte>, const RawSampleInfo&)>& fn, size_t max) {
  return take_samples(
      [&](RawSample&& s, const RawSampleInfo& info) {
        const Pieces pieces = s.pieces();
        if (pieces.size() <= 1) return fn(pieces.empty() ? std::span<const std::byte>{} : pieces[0], info);
        gathered_.resize(s.size());
        raw_data(s.held_)->copy_out(0, s.size(), gathered_.data());
        fn(gathered_, info);
      },
      max);
}

RawSample::RawSample(RawSample&& o) noexcept
    : held_(std::exchange(o.held_, nullptr)),
      pieces_(std::exchange(o.pieces_, nullptr)),
      whole_(std::exchange(o.whole_, {})),
      size_(std::exchange(o.size_, 0)) {}

RawSample& RawSample::operator=(RawSample&& o) noexcept {
  if (this != &o) {
    if (held_ != nullptr) ddsi_serdata_unref(held_);
    held_ = std::exchange(o.held_, nullptr);
    pieces_ = std::exchange(o.pieces_, nullptr);
    whole_ = std::exchange(o.whole_, {});
    size_ = std::exchange(o.size_, 0);
  }
  return *this;
}

RawSample::~RawSample() {
  if (held_ != nullptr) ddsi_serdata_unref(held_);
  held_ = nullptr;
}

size_t RawReader::take_samples(const std::function<void(RawSample&&, const RawSampleInfo&)>& fn, size_t max) {
  constexpr size_t kBatch = 64;
  std::array<ddsi_serdata*, kBatch> sd{};
  std::array<dds_sample_info_t, kBatch> si{};
  const auto n =
      dds_takecdr(reader_.get(), sd.data(), static_cast<uint32_t>(std::min(max, kBatch)), si.data(), DDS_ANY_STATE);
  if (n <= 0) return 0;
  const auto count = static_cast<size_t>(n);
  size_t i = 0;
  try {
    for (; i < count; ++i) {
      const RawSerdata* d = raw_data(sd[i]);
      RawSampleInfo info{
          si[i].source_timestamp, si[i].publication_handle, si[i].instance_handle, si[i].valid_data, d->arrival,
          d->reception_ns};
      RawSample sample;
      if (si[i].valid_data) {
        sample.held_ = sd[i];  // the take's reference, now the sample's
        sd[i] = nullptr;
        sample.size_ = d->size;
        if (d->in_pieces()) {
          sample.pieces_ = &d->received.pieces;
        } else {
          sample.whole_ = std::span<const std::byte>(d->bytes.begin(), d->size);
        }
      } else {
        ddsi_serdata_unref(sd[i]);
      }
      fn(std::move(sample), info);
    }
  } catch (...) {
    for (size_t j = i + 1; j < count; ++j) ddsi_serdata_unref(sd[j]);
    throw;
  }
  return count;
}

RawWriter::RawWriter(const Participant& participant, const TypeBlobs& type, const std::string& topic, const Qos& qos,
                     const dyn::TypeRef& structure) {
  auto [t, st] =
      raw_topic(participant, topic, type.type_name, type.keyed, type.type_information, type.type_mapping, structure);
  topic_ = std::move(t);
  sertype_ = st;
  writer_ = Entity(MITORI_DDS(dds_create_writer(participant.handle(), topic_.get(), qos.get(), nullptr)));
  MITORI_DDS(dds_set_status_mask(writer_.get(), kWriterStatusMask));
}

RawWriter::~RawWriter() = default;

Status RawWriter::write(std::span<const std::byte> cdr, int64_t source_timestamp_ns) {
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<std::byte*>(cdr.data());
  iov.iov_len = static_cast<ddsrt_iov_len_t>(cdr.size());
  ddsi_serdata* d = raw_from_ser_iov(sertype_, SDK_DATA, 1, &iov, cdr.size());
  dds_return_t rc;
  if (source_timestamp_ns >= 0) {
    d->timestamp.v = source_timestamp_ns;
    d->statusinfo = 0;
    rc = dds_forwardcdr(writer_.get(), d);
  } else {
    rc = dds_writecdr(writer_.get(), d);
  }
  return Status(rc);
}

uint32_t RawWriter::matched_readers() const {
  dds_publication_matched_status_t s;
  if (dds_get_publication_matched_status(writer_.get(), &s) < 0) return 0;
  return s.current_count;
}

}  // namespace mitori::mesh

namespace mitori::mesh {

std::shared_ptr<const dds_typeinfo_t> copy_type_info(const dds_typeinfo_t* info) {
  if (info == nullptr) return nullptr;
  dds_typeinfo_t* copy = ddsi_typeinfo_dup(info);
  return std::shared_ptr<const dds_typeinfo_t>(
      copy, [](const dds_typeinfo_t* p) { dds_free_typeinfo(const_cast<dds_typeinfo_t*>(p)); });
}

}  // namespace mitori::mesh
