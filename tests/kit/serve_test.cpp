// Tests of --serve's server: the address and port it accepts, the errors that name --serve, the
// token (the page and the WebSocket refused without it or with a wrong one), the messages both
// ways, and nothing left behind.
#include "kit/serve.hpp"

#include "grading/catch.hpp"
#include <civetweb.h>

#include <condition_variable>
#include <filesystem>
#include <iterator>
#include <mutex>
#include <string>
#include <vector>

using kit::parse_serve_address;
using kit::Server;

namespace {

/// The HTTP status of GET path from the server, or -1 when it could not connect.
int http_status(int port, const std::string& path) {
    char error[256] = "";
    mg_connection* c = mg_download("127.0.0.1", port, 0, error, sizeof error,
                                   "GET %s HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n", path.c_str());
    if (!c) return -1;
    const int status = mg_get_response_info(c)->status_code;
    mg_close_connection(c);
    return status;
}

/// True when a WebSocket to path opens.
bool websocket_opens(int port, const std::string& path) {
    char error[256] = "";
    auto on_data = [](mg_connection*, int, char*, size_t, void*) { return 1; };
    auto on_close = [](const mg_connection*, void*) {};
    mg_connection* c =
        mg_connect_websocket_client("127.0.0.1", port, 0, error, sizeof error, path.c_str(),
                                    nullptr, on_data, on_close, nullptr);
    if (!c) return false;
    mg_close_connection(c);
    return true;
}

/// A WebSocket client that keeps what the server sends: "text:..." or "binary:<its header>".
struct Client {
    std::mutex mutex;
    std::condition_variable arrived;
    std::vector<std::string> got;
    mg_connection* conn = nullptr;

    explicit Client(int port, const std::string& token) {
        char error[256] = "";
        auto on_data = [](mg_connection*, int bits, char* data, size_t n, void* self) {
            auto* me = static_cast<Client*>(self);
            std::string m(data, n);
            if ((bits & 0xf) == MG_WEBSOCKET_OPCODE_BINARY && n >= 4) {
                const size_t h = size_t(static_cast<unsigned char>(data[0])) |
                                 size_t(static_cast<unsigned char>(data[1])) << 8;
                m = "binary:" + m.substr(4, h);
            } else {
                m = "text:" + m;
            }
            {
                std::lock_guard<std::mutex> lock(me->mutex);
                me->got.push_back(m);
            }
            me->arrived.notify_all();
            return 1;
        };
        auto on_close = [](const mg_connection*, void*) {};
        conn = mg_connect_websocket_client("127.0.0.1", port, 0, error, sizeof error,
                                           ("/ws?token=" + token).c_str(), nullptr, on_data,
                                           on_close, this);
    }
    ~Client() {
        if (conn) mg_close_connection(conn);
    }
    /// Waits for a message containing `part` and returns it. No clock: a message that never
    /// comes leaves the test to ctest's time limit, which fails it.
    std::string wait_for(const std::string& part) {
        std::unique_lock<std::mutex> lock(mutex);
        std::string found;
        arrived.wait(lock, [&] {
            for (const std::string& m : got)
                if (m.find(part) != std::string::npos) return found = m, true;
            return false;
        });
        return found;
    }
    void send(const std::string& text) {
        std::string copy = text;
        mg_websocket_client_write(conn, MG_WEBSOCKET_OPCODE_TEXT, copy.data(), copy.size());
    }
};

/// The threads of this process now.
long thread_count() {
    const std::filesystem::directory_iterator tasks("/proc/self/task");
    return long(std::distance(std::filesystem::begin(tasks), std::filesystem::end(tasks)));
}

}  // namespace

TEST_CASE("serve: --serve takes PORT or IPV4:PORT, 127.0.0.1 by default", "[serve]") {
    CHECK(parse_serve_address("8765").host == "127.0.0.1");
    CHECK(parse_serve_address("8765").port == 8765);
    CHECK(parse_serve_address("0.0.0.0:80").host == "0.0.0.0");
    CHECK(parse_serve_address("localhost:0").host == "127.0.0.1");
    CHECK(parse_serve_address("localhost:0").port == 0);
    for (const char* bad : {"", "65536", "-1", "80x", "host:80", ":80", "1.2.3:80", "[::1]:80",
                            "127.0.0.1:", "99999999999"}) {
        CAPTURE(bad);
        try {
            parse_serve_address(bad);
            FAIL("accepted");
        } catch (const std::invalid_argument& e) {
            CHECK(std::string(e.what()).rfind("--serve", 0) == 0);
        }
    }
}

TEST_CASE("serve: a port in use is refused, naming --serve and the port", "[serve]") {
    Server first({"127.0.0.1", 0}, "test");
    REQUIRE(first.port() > 0);
    try {
        Server second({"127.0.0.1", first.port()}, "test");
        FAIL("a second server listened on the same port");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        CAPTURE(what);
        CHECK(what.find("--serve 127.0.0.1:" + std::to_string(first.port())) == 0);
        CHECK(what.find("is in use") != std::string::npos);
    }
}

TEST_CASE("serve: the page and the WebSocket need the run's token", "[serve]") {
    Server server({"127.0.0.1", 0}, "test");
    const int port = server.port();
    const std::string token = server.token();
    REQUIRE(token.size() == 32);
    CHECK(server.url() == "http://127.0.0.1:" + std::to_string(port) + "/?token=" + token);
    CHECK(Server({"127.0.0.1", 0}, "another").token() != token);  // a new one every run

    CHECK(http_status(port, "/?token=" + token) == 200);
    CHECK(http_status(port, "/") == 403);
    CHECK(http_status(port, "/?token=") == 403);
    CHECK(http_status(port, "/?token=" + token.substr(1)) == 403);
    CHECK(http_status(port, "/?token=" + std::string(32, '0')) == 403);
    CHECK(http_status(port, "/other?token=" + token) == 404);

    CHECK(websocket_opens(port, "/ws?token=" + token));
    CHECK_FALSE(websocket_opens(port, "/ws"));
    CHECK_FALSE(websocket_opens(port, "/ws?token=" + std::string(32, '0')));
    CHECK_FALSE(websocket_opens(port, "/ws?token=" + token + "0"));
}

TEST_CASE("serve: a server leaves no thread and no open port behind", "[serve]") {
    const long before = thread_count();
    int port = 0;
    {
        Server server({"127.0.0.1", 0}, "test");
        port = server.port();
        CHECK(thread_count() > before);
        CHECK(websocket_opens(port, "/ws?token=" + server.token()));
    }
    CHECK(thread_count() == before);
    CHECK(http_status(port, "/") == -1);  // nothing listens there any more
}

TEST_CASE("serve: frames go out when they change, and the first tab's input comes back",
          "[serve]") {
    Server server({"127.0.0.1", 0}, "a \"title\"");
    Client first(server.port(), server.token());
    REQUIRE(first.conn);
    CHECK(first.wait_for("\"role\":\"control\"") != "");
    CHECK(first.wait_for("\"title\":\"a \\\"title\\\"\"") != "");  // escaped for JSON

    std::vector<unsigned char> pixels(8 * 4 * 4, 0xff);  // 8 x 4, white
    server.send_frame({1, 0, false}, pixels.data(), 8, 4, 32);
    const std::string frame = first.wait_for("\"n\":1,");
    CAPTURE(frame);
    CHECK(frame.rfind("binary:{\"kind\":\"frame\"", 0) == 0);
    CHECK(frame.find("\"w\":8,\"h\":4,\"x\":0,\"y\":0,\"pw\":8,\"ph\":4") != std::string::npos);

    server.send_frame({2, 0, true}, pixels.data(), 8, 4, 32);  // the same picture: state only
    CHECK(first.wait_for("text:{\"kind\":\"state\",\"n\":2,\"seq\":0,\"settled\":true") != "");

    pixels[4 * (8 * 2 + 5)] = 0;  // one pixel changes, at (5, 2): only it goes out
    server.send_frame({3, 0, true}, pixels.data(), 8, 4, 32);
    CHECK(first.wait_for("\"x\":5,\"y\":2,\"pw\":1,\"ph\":1") != "");

    Client second(server.port(), server.token());
    REQUIRE(second.conn);
    CHECK(second.wait_for("\"role\":\"watch\"") != "");
    CHECK(second.wait_for("\"pw\":8,\"ph\":4") != "");  // a new tab: the whole frame

    second.send("in 5 0 tab");  // a watcher's keys are dropped
    first.send("in 7 1 space");
    first.send("size 640 360");
    std::vector<kit::ServeMessage> got;
    for (int i = 0; i < 100 && got.size() < 2; ++i)
        for (const auto& m : server.wait(0.1)) got.push_back(m);
    REQUIRE(got.size() == 2);
    CHECK(got[0].kind == kit::ServeMessage::Kind::input);
    CHECK(got[0].token == "space");
    CHECK(got[0].seq == 7);
    CHECK(got[0].shift);
    CHECK(got[1].kind == kit::ServeMessage::Kind::size);
    CHECK(got[1].size == kit::ivec2(640, 360));
}
