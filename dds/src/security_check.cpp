#include "fdi/dds/security_check.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <vector>

namespace fdi::dds {

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
void bio_free(BIO* b) { BIO_free(b); }
using Bio = std::unique_ptr<BIO, Deleter<BIO, bio_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;

/// OpenSSL's last queued reason (empty if none); empties the queue.
std::string openssl_reason() {
  unsigned long code = 0, last = 0;
  while ((code = ERR_get_error()) != 0) last = code;
  if (last == 0) return "";
  const char* reason = ERR_reason_error_string(last);
  return reason ? reason : "error " + std::to_string(last);
}

[[noreturn]] void fail(const std::string& what) {
  ERR_clear_error();
  throw SecurityError(what);
}

Bio open_file(const std::string& path, const std::string& what) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) fail(what + " " + path + ": cannot be read");
  return b;
}

Cert read_cert(const std::string& path, const std::string& what) {
  Bio b = open_file(path, what);
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail(what + " " + path + ": not a PEM certificate (" + openssl_reason() + ")");
  return c;
}

// Never prompts for a pass phrase: the participant is given none either.
int no_passphrase(char*, int, int, void*) { return -1; }

Key read_key(const std::string& path) {
  Bio b = open_file(path, "private key");
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, no_passphrase, nullptr));
  if (!k) fail("private key " + path + ": not an unencrypted PEM private key (" + openssl_reason() + ")");
  return k;
}

std::string drain(BIO* b) {
  std::string text;
  char buf[4096];
  int n = 0;
  while ((n = BIO_read(b, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  return text;
}

std::string subject_of(const X509_NAME* name) {  // RFC 2253 (CN first), as Fast DDS prints it
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return drain(b.get());
}
std::string subject_of(const X509* c) { return subject_of(X509_get_subject_name(c)); }

std::string utc(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

/// `what path ("subject")`: how every message names a certificate.
std::string named(const std::string& what, const std::string& path, const X509* c) {
  return what + " " + path + " (\"" + subject_of(c) + "\")";
}

void check_validity(const std::string& what, const std::string& path, const X509* c) {
  if (X509_cmp_current_time(X509_get0_notBefore(c)) > 0)
    fail(named(what, path, c) + ": not valid yet, only from " + utc(X509_get0_notBefore(c)));
  if (X509_cmp_current_time(X509_get0_notAfter(c)) < 0)
    fail(named(what, path, c) + ": expired on " + utc(X509_get0_notAfter(c)));
}

Store store_of(X509* ca) {
  Store s(X509_STORE_new());
  if (!s || X509_STORE_add_cert(s.get(), ca) != 1) fail("cannot set up an OpenSSL certificate store (" + openssl_reason() + ")");
  return s;
}

void check_signed_by(const config::SecurityConfig& s, X509* cert, X509* ca) {
  Store store = store_of(ca);
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1)
    fail("cannot set up an OpenSSL certificate check (" + openssl_reason() + ")");
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_NO_CHECK_TIME);  // the dates are checked apart, said apart
  if (X509_verify_cert(ctx.get()) == 1) return;
  const std::string cert_name = named("certificate", s.certificate, cert), ca_name = named("identity CA", s.identity_ca, ca);
  if (X509_NAME_cmp(X509_get_issuer_name(cert), X509_get_subject_name(ca)) != 0)
    fail(cert_name + ": issued by another CA (\"" + subject_of(X509_get_issuer_name(cert)) + "\"), not by " + ca_name);
  fail(cert_name + ": does not verify against " + ca_name + " (" +
       X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + "; another CA of the same name?)");
}

/// The signed content of an S/MIME document, verified against `ca`.
std::string signed_content(const std::string& what, const std::string& path, const std::string& ca_path, X509* ca) {
  Bio in = open_file(path, what);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) fail(what + " " + path + ": not an S/MIME signed document (" + openssl_reason() + ")");
  Store store = store_of(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    fail(what + " " + path + ": signature does not verify against " + named("permissions CA", ca_path, ca) + " (" +
         openssl_reason() + ")");
  return drain(out.get());
}

std::string trim(const std::string& t) {
  const auto b = t.find_first_not_of(" \t\r\n"), e = t.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : t.substr(b, e - b + 1);
}

/// The text of the first <tag>...</tag> in `xml` (entities &amp; &lt; &gt; &quot; &apos; decoded).
std::string element(const std::string& xml, const std::string& tag) {
  const auto b = xml.find("<" + tag + ">");
  if (b == std::string::npos) return "";
  const auto start = b + tag.size() + 2, e = xml.find("</" + tag + ">", start);
  if (e == std::string::npos) return "";
  std::string raw = trim(xml.substr(start, e - start)), text;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    bool decoded = false;
    for (const auto& [entity, c] : {std::pair{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}})
      if (raw.compare(i, std::char_traits<char>::length(entity), entity) == 0) {
        text += c;
        i += std::char_traits<char>::length(entity) - 1;
        decoded = true;
        break;
      }
    if (!decoded) text += raw[i];
  }
  return text;
}

/// The attributes of a subject name, in order, each trimmed: Fast DDS 2.9 compares the
/// permissions' subject_name with the certificate's RFC 2253 subject attribute by attribute in
/// this order ("CN=a, O=b" matches "CN=a,O=b"; "O=b, CN=a" does not).
std::vector<std::string> attributes(const std::string& name) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '\\' && i + 1 < name.size()) {
      cur += name[i];
      cur += name[++i];
    } else if (name[i] == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += name[i];
    }
  }
  out.push_back(trim(cur));
  return out;
}

/// An xs:dateTime of a grant's validity (the first 19 characters, UTC) as a time_t; -1 if none.
std::time_t grant_time(const std::string& t) {
  std::tm tm{};
  if (std::sscanf(t.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
                  &tm.tm_sec) != 6)
    return -1;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return timegm(&tm);
}

/// Whether the <domains> lists inside `xml` (ids and id ranges) hold `domain`; also the lists as text.
bool allows_domain(const std::string& xml, int domain, std::string& listed) {
  bool found = false;
  for (std::size_t at = xml.find("<domains>"); at != std::string::npos; at = xml.find("<domains>", at + 1)) {
    const auto end = xml.find("</domains>", at);
    const std::string list = xml.substr(at, end == std::string::npos ? std::string::npos : end - at);
    for (std::size_t i = list.find("<id>"); i != std::string::npos; i = list.find("<id>", i + 1)) {
      const std::string id = element(list.substr(i), "id");
      listed += (listed.empty() ? "" : ", ") + id;
      found = found || id == std::to_string(domain);
    }
    for (std::size_t r = list.find("<id_range>"); r != std::string::npos; r = list.find("<id_range>", r + 1)) {
      const std::string range = element(list.substr(r), "id_range");
      const std::string lo = element(range, "min"), hi = element(range, "max");
      listed += (listed.empty() ? "" : ", ") + (lo.empty() ? "0" : lo) + "-" + (hi.empty() ? "232" : hi);
      const long l = lo.empty() ? 0 : std::strtol(lo.c_str(), nullptr, 10), h = hi.empty() ? 232 : std::strtol(hi.c_str(), nullptr, 10);
      found = found || (domain >= l && domain <= h);
    }
  }
  if (listed.empty()) listed = "none";
  return found;
}

void check_grant(const config::SecurityConfig& s, const std::string& xml, const X509* cert, int domain) {
  const std::string subject = subject_of(cert);
  std::vector<std::string> granted;
  bool other_order = false;  // a grant with the same attributes in another order
  auto sorted = [](std::vector<std::string> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  for (std::size_t at = xml.find("<grant"); at != std::string::npos; at = xml.find("<grant", at + 1)) {
    const auto end = xml.find("</grant>", at);
    const std::string grant = xml.substr(at, end == std::string::npos ? std::string::npos : end - at);
    const std::string name = element(grant, "subject_name");
    if (attributes(name) != attributes(subject)) {
      granted.push_back("\"" + name + "\"");
      other_order = other_order || sorted(attributes(name)) == sorted(attributes(subject));
      continue;
    }
    const std::string from = element(grant, "not_before"), to = element(grant, "not_after");
    const std::time_t t0 = grant_time(from), t1 = grant_time(to), now = std::time(nullptr);
    if (t0 < 0 || t1 < 0)
      fail("permissions " + s.permissions + ": the grant for \"" + subject + "\" has no validity not_before/not_after dates");
    if (now < t0 || now > t1)
      fail("permissions " + s.permissions + ": the grant for \"" + subject + "\" is valid from " + from + " to " + to +
           " (UTC), not now");
    std::string listed;
    const auto allow = grant.find("<allow_rule>");
    if (domain >= 0 && (allow == std::string::npos || !allows_domain(grant.substr(allow), domain, listed)))
      fail("permissions " + s.permissions + ": the grant for \"" + subject + "\" allows no rule on DDS domain " +
           std::to_string(domain) + " (its domains: " + listed + ")");
    return;
  }
  std::string list;
  for (const auto& g : granted) list += (list.empty() ? "" : ", ") + g;
  fail("permissions " + s.permissions + ": no grant for the subject \"" + subject + "\" of certificate " + s.certificate +
       (list.empty() ? " (no grant at all)" : " (it grants " + list + ")") +
       (other_order ? "; Fast DDS 2.9 compares the attributes in the certificate's order, CN first" : ""));
}

}  // namespace

void check_security(const config::SecurityConfig& s, int domain) {
  if (!s.enabled()) return;
  ERR_clear_error();
  const Cert identity_ca = read_cert(s.identity_ca, "identity CA");
  const Cert cert = read_cert(s.certificate, "certificate");
  const Key key = read_key(s.private_key);
  const Cert permissions_ca = read_cert(s.permissions_ca, "permissions CA");

  check_validity("identity CA", s.identity_ca, identity_ca.get());
  check_signed_by(s, cert.get(), identity_ca.get());
  check_validity("certificate", s.certificate, cert.get());
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    fail("private key " + s.private_key + ": does not match " + named("certificate", s.certificate, cert.get()));
  check_validity("permissions CA", s.permissions_ca, permissions_ca.get());
  const std::string governance = signed_content("governance", s.governance, s.permissions_ca, permissions_ca.get());
  if (std::string listed; domain >= 0 && !allows_domain(governance, domain, listed))
    fail("governance " + s.governance + ": no domain rule for DDS domain " + std::to_string(domain) + " (its domains: " + listed + ")");
  const std::string permissions = signed_content("permissions", s.permissions, s.permissions_ca, permissions_ca.get());
  check_grant(s, permissions, cert.get(), domain);
  ERR_clear_error();
}

}  // namespace fdi::dds
