// snn-nav-fastdds-peer: a small eProsima Fast DDS 2.x client that talks to
// ROS 2 nodes the way an rmw_fastrtps node would (ROS 2's default RMW), for
// the interop tests (tests/interop_fastdds.rs). Built by
// scripts/setup-fastdds.sh into target/fastdds-peer/. The parameter commands
// are in services.hpp, the message types in msgs.hpp, CDR and JSON in cdr.hpp.
//
//   snn-nav-fastdds-peer list [--wait-for TOPIC]... [--duration S]
//   snn-nav-fastdds-peer echo TOPIC [TYPE] [--count N] [--reliable]
//   snn-nav-fastdds-peer pub TOPIC TYPE [FIELD=VALUE[,FIELD=VALUE]...] [--rate HZ] [--count N] [--best-effort]
//   snn-nav-fastdds-peer param-list NODE [--prefix P]...
//   snn-nav-fastdds-peer param-get NODE NAME...
//   snn-nav-fastdds-peer param-set NODE NAME=VALUE...
//   snn-nav-fastdds-peer rosout [--count N] [--name LOGGER]
//   snn-nav-fastdds-peer types
//
// Common options: --domain D (else $ROS_DOMAIN_ID, else 0), --timeout S
// (default 10; the command fails when it has not finished by then; 0: no
// limit).
//
// Networking is loopback only, always: builtin transports off, one UDPv4
// transport whose interface whitelist is 127.0.0.1, metatraffic and default
// unicast locators 127.0.0.1, initial peers 127.0.0.1 (participant ids
// 0..kInitialPeersRange-1), no multicast locators at all.
//
// Output: stdout carries the result only (one JSON object per line for
// echo / rosout / param-get / param-set; `ros2 topic list -t` lines for
// list; names for param-list). Progress, timings and Fast DDS's own log go
// to stderr. Exit status: 0 done, 1 timed out / not found, 2 usage error,
// 3 no service server matched, 4 a parameter was not set.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/WriteParams.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "cdr.hpp"
#include "msgs.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::Duration_t;
using Clock = std::chrono::steady_clock;

namespace peer {
namespace {

// Participant ids 0..N-1 on 127.0.0.1 get this participant's SPDP
// announcements (Fast DDS's default is 4): room for ~10 participants of a
// test on one host, with margin for ids other processes hold.
constexpr uint32_t kInitialPeersRange = 32;

std::atomic<bool> g_stop{false};
const Clock::time_point g_start = Clock::now();

double since_start_ms() {
    return std::chrono::duration<double, std::milli>(Clock::now() - g_start).count();
}

void note(const std::string& s) {
    std::fprintf(stderr, "fastdds-peer: %s\n", s.c_str());
}

void out_line(const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
}

// ---------------------------------------------------------------- arguments

struct Args {
    std::string command;
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>> options;  // --name -> values
    std::set<std::string> flags;

    bool flag(const std::string& f) const { return flags.count(f) > 0; }
    std::optional<std::string> opt(const std::string& o) const {
        auto it = options.find(o);
        if (it == options.end() || it->second.empty()) return std::nullopt;
        return it->second.back();
    }
    std::vector<std::string> all(const std::string& o) const {
        auto it = options.find(o);
        return it == options.end() ? std::vector<std::string>{} : it->second;
    }
    double num(const std::string& o, double dflt) const {
        auto v = opt(o);
        if (!v) return dflt;
        char* end = nullptr;
        double d = std::strtod(v->c_str(), &end);
        if (end == v->c_str() || *end != '\0') {
            note("--" + o + ": not a number: " + *v);
            std::exit(2);
        }
        return d;
    }
};

const char* kUsage =
    "usage: snn-nav-fastdds-peer COMMAND [ARGS] [--domain D] [--timeout S]\n"
    "  list [--wait-for TOPIC]... [--duration S]   topics as `ros2 topic list -t` prints them\n"
    "  echo TOPIC [TYPE] [--count N] [--reliable]  samples as one JSON object per line\n"
    "  pub TOPIC TYPE [F=V[,F=V]...] [--rate HZ] [--count N (0: until stopped)] [--best-effort]\n"
    "  param-list NODE [--prefix P]...             parameter names, one per line\n"
    "  param-get NODE NAME...                      {\"name\":..,\"type\":..,\"value\":..} per name\n"
    "  param-set NODE NAME=VALUE...                {\"name\":..,\"successful\":..,\"reason\":..} per name\n"
    "  rosout [--count N] [--name LOGGER]          /rosout records, one JSON object per line\n"
    "  types                                       the message types it knows\n"
    "Domain: --domain, else $ROS_DOMAIN_ID, else 0. --timeout S: default 10, 0 = none.\n"
    "Loopback (127.0.0.1) only.\n";

Args parse_args(int argc, char** argv) {
    static const std::set<std::string> kFlags = {"reliable", "best-effort", "help"};
    Args a;
    for (int i = 1; i < argc; ++i) {
        std::string s = argv[i];
        if (s.rfind("--", 0) == 0 && s.size() > 2) {
            std::string name = s.substr(2);
            auto eq = name.find('=');
            if (eq != std::string::npos) {
                a.options[name.substr(0, eq)].push_back(name.substr(eq + 1));
            } else if (kFlags.count(name)) {
                a.flags.insert(name);
            } else if (i + 1 < argc) {
                a.options[name].push_back(argv[++i]);
            } else {
                note("option --" + name + " needs a value");
                std::exit(2);
            }
        } else if (a.command.empty()) {
            a.command = s;
        } else {
            a.positional.push_back(s);
        }
    }
    return a;
}

// ---------------------------------------------------------------- types

struct TypeEntry {
    std::string ros;
    std::function<fdds::TopicDataType*()> make;
    std::function<std::string(void*)> json;
    std::function<std::string(void*, const std::string&, const std::string&)> set;
};

template <class T> TypeEntry entry() {
    return TypeEntry{
        T::ros_name,
        [] { return new RosType<T>(); },
        [](void* d) { return to_json(*static_cast<T*>(d)); },
        [](void* d, const std::string& p, const std::string& v) {
            return set_path(*static_cast<T*>(d), p, v);
        },
    };
}

const std::vector<TypeEntry>& registry() {
    static const std::vector<TypeEntry> r = {
        entry<Range>(),        entry<ColourReading>(), entry<Odometry>(),
        entry<Twist>(),        entry<TwistStamped>(),  entry<Log>(),
        entry<ListParameters_Request>(), entry<ListParameters_Response>(),
        entry<GetParameters_Request>(),  entry<GetParameters_Response>(),
        entry<SetParameters_Request>(),  entry<SetParameters_Response>(),
    };
    return r;
}

const TypeEntry* find_type(const std::string& ros) {
    for (auto& e : registry())
        if (e.ros == ros) return &e;
    return nullptr;
}

// "/ultrasonic/left" or "ultrasonic/left" -> "rt/ultrasonic/left"
std::string dds_topic(const std::string& ros_topic) {
    return "rt" + (ros_topic.rfind('/', 0) == 0 ? ros_topic : "/" + ros_topic);
}

std::string node_fqn(const std::string& node) {
    return node.rfind('/', 0) == 0 ? node : "/" + node;
}

// ---------------------------------------------------------------- participant

// What discovery has reported: remote topics and their types, and when the
// first remote participant appeared.
class Discovery : public fdds::DomainParticipantListener {
public:
    void on_participant_discovery(fdds::DomainParticipant*,
                                  frtps::ParticipantDiscoveryInfo&& info) override {
        if (info.status != frtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
        std::lock_guard<std::mutex> g(m_);
        ++participants_;
        char buf[320];
        std::snprintf(buf, sizeof buf, "discovered participant '%s' after %.0f ms",
                      info.info.m_participantName.c_str(), since_start_ms());
        note(buf);
    }
    void on_publisher_discovery(fdds::DomainParticipant*, frtps::WriterDiscoveryInfo&& info) override {
        if (info.status != frtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
        add(info.info.topicName().to_string(), info.info.typeName().to_string(), true);
    }
    void on_subscriber_discovery(fdds::DomainParticipant*, frtps::ReaderDiscoveryInfo&& info) override {
        if (info.status != frtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
        add(info.info.topicName().to_string(), info.info.typeName().to_string(), false);
    }

    // DDS topic -> DDS type names seen on it.
    std::map<std::string, std::set<std::string>> topics() {
        std::lock_guard<std::mutex> g(m_);
        return topics_;
    }
    // The DDS type of a remote writer on `topic`, if one was seen.
    std::optional<std::string> writer_type(const std::string& topic) {
        std::lock_guard<std::mutex> g(m_);
        auto it = writer_types_.find(topic);
        if (it == writer_types_.end()) return std::nullopt;
        return it->second;
    }

private:
    void add(const std::string& topic, const std::string& type, bool writer) {
        std::lock_guard<std::mutex> g(m_);
        topics_[topic].insert(type);
        if (writer) writer_types_[topic] = type;
    }
    std::mutex m_;
    int participants_ = 0;
    std::map<std::string, std::set<std::string>> topics_;
    std::map<std::string, std::string> writer_types_;
};

class Peer {
public:
    Peer(int domain, Discovery* listener) : domain_(domain) {
        fdds::DomainParticipantQos q;
        q.name("snn_nav_fastdds_peer");

        // One UDPv4 transport, 127.0.0.1 only; no shared memory, no
        // builtin (all-interface) transports.
        q.transport().use_builtin_transports = false;
        auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
        udp->interfaceWhiteList.emplace_back("127.0.0.1");
        udp->maxInitialPeersRange = kInitialPeersRange;
        q.transport().user_transports.push_back(udp);

        // Port 0: Fast DDS fills in the well-known port of this
        // participant id (metatraffic / user unicast), or of each id in
        // the initial-peers range.
        frtps::Locator_t lo;
        lo.kind = LOCATOR_KIND_UDPv4;
        frtps::IPLocator::setIPv4(lo, 127, 0, 0, 1);
        lo.port = 0;
        auto& wire = q.wire_protocol();
        wire.builtin.metatrafficUnicastLocatorList.push_back(lo);
        wire.builtin.metatrafficMulticastLocatorList.clear();
        wire.builtin.initialPeersList.push_back(lo);
        wire.builtin.avoid_builtin_multicast = true;
        wire.default_unicast_locator_list.push_back(lo);
        wire.default_multicast_locator_list.clear();

        auto* f = fdds::DomainParticipantFactory::get_instance();
        participant_ = f->create_participant(domain, q, listener, fdds::StatusMask::none());
        if (!participant_) {
            note("cannot create a Fast DDS participant on domain " + std::to_string(domain));
            std::exit(1);
        }
        publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
        subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
        char buf[96];
        std::snprintf(buf, sizeof buf, "participant up on domain %d after %.0f ms", domain,
                      since_start_ms());
        note(buf);
    }

    ~Peer() {
        participant_->delete_contained_entities();
        fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }

    int domain() const { return domain_; }

    fdds::Topic* topic(const std::string& name, const TypeEntry& t) {
        auto it = topics_.find(name);
        if (it != topics_.end()) return it->second;
        fdds::TypeSupport ts(t.make());
        ts.register_type(participant_);
        fdds::Topic* topic = participant_->create_topic(name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
        if (!topic) {
            note("cannot create topic " + name);
            std::exit(1);
        }
        types_[name] = ts;
        topics_[name] = topic;
        return topic;
    }

    fdds::TypeSupport type_of(const std::string& topic) { return types_.at(topic); }

    fdds::DataWriter* writer(fdds::Topic* t, const fdds::DataWriterQos& q) {
        auto* w = publisher_->create_datawriter(t, q);
        if (!w) {
            note("cannot create a writer on " + t->get_name());
            std::exit(1);
        }
        return w;
    }

    fdds::DataReader* reader(fdds::Topic* t, const fdds::DataReaderQos& q) {
        auto* r = subscriber_->create_datareader(t, q);
        if (!r) {
            note("cannot create a reader on " + t->get_name());
            std::exit(1);
        }
        return r;
    }

private:
    int domain_;
    fdds::DomainParticipant* participant_ = nullptr;
    fdds::Publisher* publisher_ = nullptr;
    fdds::Subscriber* subscriber_ = nullptr;
    std::map<std::string, fdds::Topic*> topics_;
    std::map<std::string, fdds::TypeSupport> types_;
};

// QoS as rclcpp makes it for the profiles used here.
fdds::DataWriterQos writer_qos(bool reliable, bool transient_local, int depth) {
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = depth;
    // The default heartbeat period is 3 s: a sample lost before the reader
    // had matched would wait that long for its repair.
    q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100000000);
    return q;
}

fdds::DataReaderQos reader_qos(bool reliable, bool transient_local, int depth) {
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = depth;
    return q;
}

// --timeout S (default 10 s); 0 or less: no limit (e.g. `pub --count 0`).
Clock::time_point deadline_of(const Args& a, double dflt = 10.0) {
    double s = a.num("timeout", dflt);
    if (s <= 0) return Clock::time_point::max();
    return Clock::now() + std::chrono::microseconds(static_cast<int64_t>(s * 1e6));
}

bool expired(Clock::time_point deadline) { return g_stop || Clock::now() >= deadline; }

void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// ---------------------------------------------------------------- list

int cmd_list(const Args& a, Peer&, Discovery& disc) {
    auto deadline = deadline_of(a, 10.0);
    auto wait_for = a.all("wait-for");
    double duration = a.num("duration", wait_for.empty() ? 2.0 : 0.0);
    auto until = Clock::now() + std::chrono::microseconds(static_cast<int64_t>(duration * 1e6));
    std::vector<std::string> missing;
    bool all_found_noted = false;
    while (true) {
        auto topics = disc.topics();
        missing.clear();
        for (auto& t : wait_for)
            if (!topics.count(dds_topic(t))) missing.push_back(t);
        if (missing.empty() && !all_found_noted && !wait_for.empty()) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "all --wait-for topics discovered after %.0f ms", since_start_ms());
            note(buf);
            all_found_noted = true;
        }
        if ((missing.empty() && Clock::now() >= until) || expired(deadline)) break;
        sleep_ms(10);
    }
    for (auto& [topic, types] : disc.topics()) {
        if (topic.rfind("rt/", 0) != 0) continue;  // services (rq/, rr/) and DDS-only topics
        std::string line = topic.substr(2) + " [";
        bool first = true;
        for (auto& t : types) {
            line += (first ? "" : ", ") + ros_type_name(t);
            first = false;
        }
        out_line(line + "]");
    }
    if (!missing.empty()) {
        std::string m;
        for (auto& t : missing) m += " " + t;
        note("not discovered within the timeout:" + m);
        return 1;
    }
    return 0;
}

// ---------------------------------------------------------------- echo

int cmd_echo(const Args& a, Peer& peer, Discovery& disc) {
    if (a.positional.empty()) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    auto deadline = deadline_of(a);
    std::string topic = dds_topic(a.positional[0]);
    std::string type;
    if (a.positional.size() > 1) {
        type = a.positional[1];
    } else {
        // As `ros2 topic echo` does: the type of the topic's publishers.
        while (!expired(deadline)) {
            if (auto t = disc.writer_type(topic)) {
                type = ros_type_name(*t);
                break;
            }
            sleep_ms(10);
        }
        if (type.empty()) {
            note("no publisher of " + a.positional[0] + " discovered; give its TYPE");
            return 1;
        }
    }
    const TypeEntry* t = find_type(type);
    if (!t) {
        note("unknown type " + type + " (see `types`)");
        return 2;
    }
    long count = static_cast<long>(a.num("count", 1));
    // Best effort matches best-effort and reliable writers alike.
    fdds::DataReader* r = peer.reader(peer.topic(topic, *t), reader_qos(a.flag("reliable"), false, 100));
    fdds::TypeSupport ts = peer.type_of(topic);
    void* data = ts.create_data();
    long got = 0;
    bool matched_noted = false;
    while ((count <= 0 || got < count) && !expired(deadline)) {
        if (!matched_noted) {
            fdds::SubscriptionMatchedStatus st;
            r->get_subscription_matched_status(st);
            if (st.current_count > 0) {
                char buf[128];
                std::snprintf(buf, sizeof buf, "reader on %s matched after %.0f ms", topic.c_str(),
                              since_start_ms());
                note(buf);
                matched_noted = true;
            }
        }
        r->wait_for_unread_message(Duration_t(0, 50000000));
        fdds::SampleInfo info;
        while ((count <= 0 || got < count) && r->take_next_sample(data, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            out_line(t->json(data));
            ++got;
        }
    }
    ts.delete_data(data);
    if (count > 0 && got < count) {
        note("received " + std::to_string(got) + " of " + std::to_string(count) + " samples on " +
             topic + " before the timeout");
        return 1;
    }
    return 0;
}

// ---------------------------------------------------------------- pub

std::vector<std::string> split_assignments(const std::vector<std::string>& args) {
    std::vector<std::string> out;
    for (auto& s : args) {
        size_t start = 0;
        while (start <= s.size()) {
            auto comma = s.find(',', start);
            std::string part = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            if (!part.empty()) out.push_back(part);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
    }
    return out;
}

void stamp_now(const TypeEntry& t, void* data) {
    auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                  std::chrono::system_clock::now().time_since_epoch())
                  .count();
    // Types without a header have no such fields: the setter says so, and
    // that is fine.
    t.set(data, "header.stamp.sec", std::to_string(ns / 1000000000));
    t.set(data, "header.stamp.nanosec", std::to_string(ns % 1000000000));
}

int cmd_pub(const Args& a, Peer& peer, Discovery&) {
    if (a.positional.size() < 2) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    auto deadline = deadline_of(a);
    std::string topic = dds_topic(a.positional[0]);
    const TypeEntry* t = find_type(a.positional[1]);
    if (!t) {
        note("unknown type " + a.positional[1] + " (see `types`)");
        return 2;
    }
    double rate = a.num("rate", 10);
    long count = static_cast<long>(a.num("count", 1));
    bool reliable = !a.flag("best-effort");

    fdds::Topic* tp = peer.topic(topic, *t);
    fdds::TypeSupport ts = peer.type_of(topic);
    void* data = ts.create_data();
    bool user_stamp = false;
    for (auto& kv : split_assignments({a.positional.begin() + 2, a.positional.end()})) {
        auto eq = kv.find('=');
        if (eq == std::string::npos) {
            note("expected FIELD=VALUE, got " + kv);
            return 2;
        }
        std::string field = kv.substr(0, eq);
        if (field.rfind("header.stamp", 0) == 0) user_stamp = true;
        std::string err = t->set(data, field, kv.substr(eq + 1));
        if (!err.empty()) {
            note(err);
            return 2;
        }
    }

    // rclcpp's default publisher QoS: reliable, volatile, keep last 10.
    fdds::DataWriter* w = peer.writer(tp, writer_qos(reliable, false, 10));
    // Samples written before the subscription matched are lost: wait.
    while (true) {
        fdds::PublicationMatchedStatus st;
        w->get_publication_matched_status(st);
        if (st.current_count > 0) break;
        if (expired(deadline)) {
            note("no subscription of " + topic + " matched before the timeout");
            return 1;
        }
        sleep_ms(5);
    }
    char buf[128];
    std::snprintf(buf, sizeof buf, "writer on %s matched after %.0f ms", topic.c_str(), since_start_ms());
    note(buf);

    auto period = std::chrono::microseconds(static_cast<int64_t>(1e6 / (rate > 0 ? rate : 10)));
    auto next = Clock::now();
    long sent = 0;
    while ((count <= 0 || sent < count) && !expired(deadline)) {
        if (!user_stamp) stamp_now(*t, data);
        if (!w->write(data)) note("write failed");
        ++sent;
        next += period;
        std::this_thread::sleep_until(next);
    }
    if (reliable) w->wait_for_acknowledgments(Duration_t(2, 0));
    note("published " + std::to_string(sent) + " samples on " + topic);
    ts.delete_data(data);
    return (count > 0 && sent < count) ? 1 : 0;
}

}  // namespace
}  // namespace peer

#include "services.hpp"

namespace peer {
namespace {

// ---------------------------------------------------------------- rosout

int cmd_rosout(const Args& a, Peer& peer, Discovery&) {
    auto deadline = deadline_of(a);
    long count = static_cast<long>(a.num("count", 1));
    auto name = a.opt("name");
    static const TypeEntry log_t = entry<Log>();
    // rcl's rosout profile: reliable, transient local (a late joiner gets
    // the history), keep last.
    fdds::DataReader* r = peer.reader(peer.topic("rt/rosout", log_t), reader_qos(true, true, 1000));
    Log rec;
    long got = 0;
    while ((count <= 0 || got < count) && !expired(deadline)) {
        r->wait_for_unread_message(Duration_t(0, 50000000));
        fdds::SampleInfo info;
        while ((count <= 0 || got < count) && r->take_next_sample(&rec, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data || (name && rec.name != *name)) continue;
            out_line(to_json(rec));
            ++got;
        }
    }
    if (count > 0 && got < count) {
        note("received " + std::to_string(got) + " of " + std::to_string(count) +
             " /rosout records before the timeout");
        return 1;
    }
    return 0;
}

void on_signal(int) { g_stop = true; }

}  // namespace
}  // namespace peer

int main(int argc, char** argv) {
    using namespace peer;
    Args a = parse_args(argc, argv);
    if (a.command.empty() || a.flag("help") || a.command == "help") {
        std::fputs(kUsage, a.command.empty() ? stderr : stdout);
        return a.command.empty() ? 2 : 0;
    }
    if (a.command == "types") {
        for (auto& t : registry()) out_line(t.ros + " " + dds_type_name(t.ros));
        return 0;
    }
    using Cmd = int (*)(const Args&, Peer&, Discovery&);
    static const std::map<std::string, Cmd> commands = {
        {"list", cmd_list},           {"echo", cmd_echo},           {"pub", cmd_pub},
        {"param-list", cmd_param_list}, {"param-get", cmd_param_get}, {"param-set", cmd_param_set},
        {"rosout", cmd_rosout},
    };
    auto it = commands.find(a.command);
    if (it == commands.end()) {
        note("unknown command " + a.command);
        std::fputs(kUsage, stderr);
        return 2;
    }

    int domain = 0;
    if (auto d = a.opt("domain")) {
        domain = std::atoi(d->c_str());
    } else if (const char* env = std::getenv("ROS_DOMAIN_ID"); env && *env) {
        domain = std::atoi(env);
    }
    if (domain < 0 || domain > 232) {
        note("domain id out of range 0..232");
        return 2;
    }

    // Nothing from the environment may widen the network: no discovery
    // server, no XML profile (which could re-enable builtin transports).
    unsetenv("ROS_DISCOVERY_SERVER");
    unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    unsetenv("FASTDDS_DEFAULT_PROFILES_FILE");
    setenv("SKIP_DEFAULT_XML", "1", 1);

    // Fast DDS logs to stdout by default; stdout is for results.
    fdds::Log::ClearConsumers();
    auto consumer = std::make_unique<fdds::StdoutErrConsumer>();
    consumer->stderr_threshold(fdds::Log::Kind::Info);
    fdds::Log::RegisterConsumer(std::move(consumer));
    fdds::Log::SetVerbosity(fdds::Log::Kind::Warning);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    int rc;
    {
        Discovery disc;
        Peer p(domain, &disc);
        rc = it->second(a, p, disc);
    }
    fdds::Log::Flush();
    return rc;
}
