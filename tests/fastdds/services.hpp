// The parameter commands of the Fast DDS test peer (param-list, param-get,
// param-set): a service client with rmw_fastrtps' request/reply mapping.
// Included by peer.cpp after the participant and QoS code it uses (one
// translation unit; the anonymous namespace is the same).
#pragma once

namespace peer {
namespace {

// ---------------------------------------------------------------- services

// A service client with the request/reply mapping rmw_fastrtps uses: the
// request goes out on rq/<node>/<service>Request with the client's reply
// reader GUID in the related sample identity (write params); the server
// answers on rr/<node>/<service>Reply with related sample identity =
// (that GUID, the request's sequence number), which is how replies are
// matched to requests. Nothing of this travels in the payload.
template <class Req, class Resp> class ServiceClient {
public:
    ServiceClient(Peer& peer, const std::string& node, const std::string& service)
        : peer_(peer), name_(node_fqn(node) + "/" + service) {
        static const TypeEntry req_t = entry<Req>();
        static const TypeEntry resp_t = entry<Resp>();
        req_topic_ = "rq" + name_ + "Request";
        resp_topic_ = "rr" + name_ + "Reply";
        // rmw's services profile: reliable, volatile, keep last.
        reader_ = peer.reader(peer.topic(resp_topic_, resp_t), reader_qos(true, false, 100));
        writer_ = peer.writer(peer.topic(req_topic_, req_t), writer_qos(true, false, 10));
    }

    // Waits until both the server's request reader and its reply writer
    // matched; false (with a message naming what is missing) at the deadline.
    bool wait_for_server(Clock::time_point deadline) {
        int w = 0, r = 0;
        while (!expired(deadline)) {
            fdds::PublicationMatchedStatus ws;
            fdds::SubscriptionMatchedStatus rs;
            writer_->get_publication_matched_status(ws);
            reader_->get_subscription_matched_status(rs);
            w = ws.current_count;
            r = rs.current_count;
            if (w > 0 && r > 0) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "service %s matched after %.0f ms", name_.c_str(),
                              since_start_ms());
                note(buf);
                return true;
            }
            sleep_ms(5);
        }
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "no server of service %s matched before the timeout (%s: %d reader(s), %s: %d "
                      "writer(s)); is the node running with parameter services, on ROS_DOMAIN_ID=%d?",
                      name_.c_str(), req_topic_.c_str(), w, resp_topic_.c_str(), r, peer_.domain());
        note(buf);
        return false;
    }

    // Sends `req` and returns the matching reply. The server's reply writer
    // may match this reader a moment after this side saw it (discovery is
    // not symmetric in time), and a reply sent before that is lost: the
    // request is re-sent every `resend` until a reply comes or the deadline.
    std::optional<Resp> call(Req req, Clock::time_point deadline,
                             std::chrono::milliseconds resend = std::chrono::milliseconds(1000)) {
        std::vector<frtps::SequenceNumber_t> sent;
        auto next_send = Clock::now();
        Resp resp;
        while (!expired(deadline)) {
            if (Clock::now() >= next_send) {
                frtps::WriteParams wp;
                wp.related_sample_identity().writer_guid(reader_->guid());
                if (!writer_->write(&req, wp)) {
                    note("writing the request on " + req_topic_ + " failed");
                    return std::nullopt;
                }
                sent.push_back(wp.sample_identity().sequence_number());
                if (sent.size() > 1) note("no reply yet from " + name_ + "; request sent again");
                next_send = Clock::now() + resend;
            }
            reader_->wait_for_unread_message(Duration_t(0, 20000000));
            fdds::SampleInfo info;
            while (reader_->take_next_sample(&resp, &info) == ReturnCode_t::RETCODE_OK) {
                if (!info.valid_data) continue;
                const auto& rel = info.related_sample_identity;
                bool ours = rel.writer_guid() == reader_->guid() || rel.writer_guid() == writer_->guid();
                bool asked = std::find(sent.begin(), sent.end(), rel.sequence_number()) != sent.end();
                if (ours && asked) {
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "reply from %s after %.0f ms", name_.c_str(), since_start_ms());
                    note(buf);
                    return resp;
                }
            }
        }
        note("no reply from " + name_ + " before the timeout (" + std::to_string(sent.size()) +
             " request(s) sent)");
        return std::nullopt;
    }

private:
    Peer& peer_;
    std::string name_, req_topic_, resp_topic_;
    fdds::DataReader* reader_;
    fdds::DataWriter* writer_;
};

template <class Req, class Resp>
std::optional<Resp> call_service(const Args& a, Peer& peer, const std::string& service, Req req, int& rc) {
    auto deadline = deadline_of(a);
    ServiceClient<Req, Resp> client(peer, a.positional[0], service);
    if (!client.wait_for_server(deadline)) {
        rc = 3;
        return std::nullopt;
    }
    auto resp = client.call(std::move(req), deadline);
    if (!resp) rc = 1;
    return resp;
}

int cmd_param_list(const Args& a, Peer& peer, Discovery&) {
    if (a.positional.size() != 1) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    ListParameters_Request req;
    req.prefixes = a.all("prefix");
    req.depth = 0;  // DEPTH_RECURSIVE
    int rc = 0;
    auto resp = call_service<ListParameters_Request, ListParameters_Response>(a, peer, "list_parameters", req, rc);
    if (!resp) return rc;
    auto names = resp->result.names;
    std::sort(names.begin(), names.end());
    for (auto& n : names) out_line(n);
    return 0;
}

std::string value_json(ParameterValue& v) {
    JsonOut j;
    switch (v.type) {
        case PARAMETER_BOOL: j.put(v.bool_value); break;
        case PARAMETER_INTEGER: j.put(v.integer_value); break;
        case PARAMETER_DOUBLE: j.put(v.double_value); break;
        case PARAMETER_STRING: j.put(v.string_value); break;
        case PARAMETER_BYTE_ARRAY: j.put(v.byte_array_value); break;
        case PARAMETER_BOOL_ARRAY: j.put(v.bool_array_value); break;
        case PARAMETER_INTEGER_ARRAY: j.put(v.integer_array_value); break;
        case PARAMETER_DOUBLE_ARRAY: j.put(v.double_array_value); break;
        case PARAMETER_STRING_ARRAY: j.put(v.string_array_value); break;
        default: return "null";
    }
    return j.out;
}

const char* type_word(uint8_t t) {
    static const char* names[] = {"not set", "bool", "integer", "double", "string",
                                  "byte_array", "bool_array", "integer_array", "double_array", "string_array"};
    return t < 10 ? names[t] : "unknown";
}

int cmd_param_get(const Args& a, Peer& peer, Discovery&) {
    if (a.positional.size() < 2) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    GetParameters_Request req;
    req.names.assign(a.positional.begin() + 1, a.positional.end());
    int rc = 0;
    auto resp = call_service<GetParameters_Request, GetParameters_Response>(a, peer, "get_parameters", req, rc);
    if (!resp) return rc;
    if (resp->values.size() != req.names.size()) {
        note("the server answered " + std::to_string(resp->values.size()) + " values for " +
             std::to_string(req.names.size()) + " names");
        return 1;
    }
    for (size_t i = 0; i < req.names.size(); ++i) {
        auto& v = resp->values[i];
        out_line("{\"name\":" + json_string(req.names[i]) + ",\"type\":" + json_string(type_word(v.type)) +
                 ",\"value\":" + value_json(v) + "}");
    }
    return 0;
}

// `ros2 param set`'s guess from the text: true/false, an integer, a
// floating-point number, else a string.
ParameterValue guess_value(const std::string& s) {
    ParameterValue v;
    char* end = nullptr;
    if (s == "true" || s == "false") {
        v.type = PARAMETER_BOOL;
        v.bool_value = s == "true";
        return v;
    }
    long long i = std::strtoll(s.c_str(), &end, 10);
    if (!s.empty() && *end == '\0') {
        v.type = PARAMETER_INTEGER;
        v.integer_value = i;
        return v;
    }
    double d = std::strtod(s.c_str(), &end);
    if (!s.empty() && *end == '\0') {
        v.type = PARAMETER_DOUBLE;
        v.double_value = d;
        return v;
    }
    v.type = PARAMETER_STRING;
    v.string_value = s;
    return v;
}

int cmd_param_set(const Args& a, Peer& peer, Discovery&) {
    if (a.positional.size() < 2) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    SetParameters_Request req;
    for (size_t i = 1; i < a.positional.size(); ++i) {
        auto& kv = a.positional[i];
        auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) {
            note("expected NAME=VALUE, got " + kv);
            return 2;
        }
        Parameter p;
        p.name = kv.substr(0, eq);
        p.value = guess_value(kv.substr(eq + 1));
        req.parameters.push_back(p);
    }
    int rc = 0;
    auto resp = call_service<SetParameters_Request, SetParameters_Response>(a, peer, "set_parameters", req, rc);
    if (!resp) return rc;
    if (resp->results.size() != req.parameters.size()) {
        note("the server answered " + std::to_string(resp->results.size()) + " results for " +
             std::to_string(req.parameters.size()) + " parameters");
        return 1;
    }
    bool all_ok = true;
    for (size_t i = 0; i < req.parameters.size(); ++i) {
        auto& r = resp->results[i];
        all_ok = all_ok && r.successful;
        out_line("{\"name\":" + json_string(req.parameters[i].name) + ",\"successful\":" +
                 (r.successful ? "true" : "false") + ",\"reason\":" + json_string(r.reason) + "}");
    }
    return all_ok ? 0 : 4;
}

}  // namespace
}  // namespace peer
