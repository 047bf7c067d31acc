// `grader serve` as a test meets it: the server started as a person starts it
// (serve_process.h), and real HTTP requests to it on loopback through libcurl.
#pragma once

#include <curl/curl.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/serve_process.h"

namespace grader::support {

// One file of a multipart body: the field, the file's name and its bytes.
struct Part {
  std::string field, filename, bytes;
};

struct Answer {
  long status = 0;      // 0: no HTTP answer (the connection closed or failed)
  std::string body;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string error;    // libcurl's, when status is 0
  nlohmann::json json() const { return nlohmann::json::parse(body, nullptr, false); }
};

namespace detail {
inline size_t keep_body(char* data, size_t size, size_t count, void* out) {
  static_cast<std::string*>(out)->append(data, size * count);
  return size * count;
}
inline size_t keep_header(char* data, size_t size, size_t count, void* out) {
  std::string line(data, size * count);
  const auto colon = line.find(':');
  if (colon != std::string::npos) {
    std::string name = line.substr(0, colon);
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    while (!value.empty() && (value.back() == '\r' || value.back() == '\n')) value.pop_back();
    (*static_cast<std::map<std::string, std::string>*>(out))[name] = value;
  }
  return size * count;
}
}  // namespace detail

// A request being made: an easy handle with its body, its headers and where the answer goes.
class Request {
 public:
  Request(const std::string& url, const std::vector<Part>& parts = {},
          const std::vector<std::string>& headers = {}, double timeout_seconds = 60)
      : curl_(curl_easy_init()) {
    curl_easy_setopt(curl_, CURLOPT_URL, url.c_str());
    curl_easy_setopt(curl_, CURLOPT_WRITEFUNCTION, &detail::keep_body);
    curl_easy_setopt(curl_, CURLOPT_WRITEDATA, &answer_.body);
    curl_easy_setopt(curl_, CURLOPT_HEADERFUNCTION, &detail::keep_header);
    curl_easy_setopt(curl_, CURLOPT_HEADERDATA, &answer_.headers);
    curl_easy_setopt(curl_, CURLOPT_TIMEOUT_MS, static_cast<long>(timeout_seconds * 1000));
    curl_easy_setopt(curl_, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(curl_, CURLOPT_PROXY, "");
    if (!parts.empty()) {
      mime_ = curl_mime_init(curl_);
      for (const Part& p : parts) {
        curl_mimepart* part = curl_mime_addpart(mime_);
        curl_mime_name(part, p.field.c_str());
        curl_mime_data(part, p.bytes.data(), p.bytes.size());
        if (!p.filename.empty()) curl_mime_filename(part, p.filename.c_str());
      }
      curl_easy_setopt(curl_, CURLOPT_MIMEPOST, mime_);
    }
    for (const std::string& h : headers) list_ = curl_slist_append(list_, h.c_str());
    // No "Expect: 100-continue" wait: the body goes at once, as browsers send it.
    list_ = curl_slist_append(list_, "Expect:");
    curl_easy_setopt(curl_, CURLOPT_HTTPHEADER, list_);
  }
  ~Request() {
    curl_easy_cleanup(curl_);
    if (mime_) curl_mime_free(mime_);
    curl_slist_free_all(list_);
  }
  Request(const Request&) = delete;
  Request& operator=(const Request&) = delete;
  CURL* handle() { return curl_; }
  void method(const char* name) { curl_easy_setopt(curl_, CURLOPT_CUSTOMREQUEST, name); }
  void raw_body(const std::string& body) {
    body_ = body;
    curl_easy_setopt(curl_, CURLOPT_POSTFIELDS, body_.data());
    curl_easy_setopt(curl_, CURLOPT_POSTFIELDSIZE, static_cast<long>(body_.size()));
  }
  // The answer, once the transfer ended with `code`.
  Answer finish(CURLcode code) {
    if (code == CURLE_OK) {
      curl_easy_getinfo(curl_, CURLINFO_RESPONSE_CODE, &answer_.status);
    } else {
      answer_.status = 0;
      answer_.error = curl_easy_strerror(code);
    }
    return answer_;
  }
  Answer perform() { return finish(curl_easy_perform(curl_)); }

 private:
  CURL* curl_;
  curl_mime* mime_ = nullptr;
  curl_slist* list_ = nullptr;
  std::string body_;
  Answer answer_;
};

inline Answer get(const std::string& url) { return Request(url).perform(); }
inline Answer post(const std::string& url, const std::vector<Part>& parts,
                   const std::vector<std::string>& headers = {}) {
  return Request(url, parts, headers).perform();
}

inline std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The two parts of a check: a submission folder's files as `task`'s file names name them.
inline std::vector<Part> shader_parts(const std::string& folder, const std::string& vertex,
                                      const std::string& fragment) {
  return {{"vertex", vertex, file_text(folder + "/" + vertex)}, {"fragment", fragment, file_text(folder + "/" + fragment)}};
}

}  // namespace grader::support
