#include "sim_host/cli/pat_sim/replay_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rmpwbc::sim {
namespace {

const char* contentType(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

void sendAll(int fd, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;  // the browser went away
    sent += static_cast<std::size_t>(n);
  }
}

void respond(int fd, int code, const char* reason, const char* type, const std::string& body) {
  std::ostringstream h;
  h << "HTTP/1.0 " << code << ' ' << reason << "\r\nContent-Type: " << type << "\r\nContent-Length: " << body.size()
    << "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n";
  sendAll(fd, h.str() + body);
}

bool readFile(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return true;
}

void handle(int fd, const ReplayServerSettings& settings) {
  std::string request;
  char buffer[2048];
  // The request line and headers: up to the blank line, at most 16 kB, 2 s.
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 16384) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 2000) <= 0) return;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) return;
    request.append(buffer, static_cast<std::size_t>(n));
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target;
  line >> method >> target;
  if (method != "GET") {
    respond(fd, 405, "Method Not Allowed", "text/plain", "only GET\n");
    return;
  }
  std::string path = target.substr(0, target.find_first_of("?#"));
  if (path == "/") path = "/index.html";
  std::string file;
  if (path == "/run.mcap") {
    file = settings.run_file;
  } else {
    const std::string name = path.substr(1);
    // Only plain names of files in the page folder.
    if (name.empty() || name.find('/') != std::string::npos || name[0] == '.') {
      respond(fd, 404, "Not Found", "text/plain", "not found\n");
      return;
    }
    file = (std::filesystem::path(settings.page_folder) / name).string();
  }
  std::string body;
  if (!readFile(file, body)) {
    respond(fd, 404, "Not Found", "text/plain", "not found\n");
    return;
  }
  respond(fd, 200, "OK", contentType(file), body);
}

}  // namespace

std::string serveReplay(const ReplayServerSettings& settings, const std::atomic<bool>& stop,
                        void (*on_listening)(int port, const ReplayServerSettings& settings)) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::string("socket(): ") + std::strerror(errno);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(settings.port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 || ::listen(fd, 16) != 0) {
    const std::string e = std::strerror(errno);
    ::close(fd);
    return "cannot listen on 127.0.0.1:" + std::to_string(settings.port) + ": " + e +
           " (is another pat-sim view running? try --port)";
  }
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  if (on_listening != nullptr) on_listening(ntohs(address.sin_port), settings);
  while (!stop.load()) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const int client = ::accept4(fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (client < 0) continue;
    handle(client, settings);
    ::close(client);
  }
  ::close(fd);
  return {};
}

}  // namespace rmpwbc::sim
