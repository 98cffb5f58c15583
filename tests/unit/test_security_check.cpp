// check_security (service/dds/security_check.hpp) on PKIs made by scripts/make-pki.sh: a valid
// set passes; each broken one throws SecurityError naming the file and the problem. The cases
// not already covered end to end by tests/security/startup_refused.sh come first.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "fdi/dds/security_check.hpp"

namespace fs = std::filesystem;
using fdi::config::SecurityConfig;
using fdi::dds::check_security;
using fdi::dds::SecurityError;

namespace {

/// Two PKIs made once for the whole run: ours (the sensor's certificate not valid yet) and one
/// from a CA of the same name (only the signature tells them apart).
struct Pkis {
  fs::path root, ours, other;
  Pkis() {
    root = fs::temp_directory_path() / ("fdi-security-check-" + std::to_string(::getpid()));
    ours = root / "ours";
    other = root / "other";
    const std::string script = std::string(FDI_SOURCE_DIR) + "/scripts/make-pki.sh";
    for (const auto& [dir, extra] : {std::pair{ours, std::string(" --not-yet-valid sensor")}, {other, std::string()}}) {
      const std::string cmd = "bash '" + script + "' '" + dir.string() + "' --domain 0" + extra + " 2>/dev/null";
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make-pki.sh failed: " + cmd);
    }
  }
  ~Pkis() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  SecurityConfig role(const std::string& r) const {
    SecurityConfig s;
    s.identity_ca = (ours / "ca.pem").string();
    s.certificate = (ours / (r + ".pem")).string();
    s.private_key = (ours / (r + ".key")).string();
    s.permissions_ca = s.identity_ca;
    s.governance = (ours / "governance.p7s").string();
    s.permissions = (ours / ("permissions_" + r + ".p7s")).string();
    s.source = "test:1";
    return s;
  }
};
const Pkis& pkis() {
  static const Pkis p;
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

/// The SecurityError's message, "" if none was thrown.
std::string error_of(const SecurityConfig& s) {
  try {
    check_security(s);
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("check_security: a valid set of every role passes; security off checks nothing", "[security]") {
  for (const char* r : {"service", "monitor", "operator"}) CHECK(error_of(pkis().role(r)).empty());
  SecurityConfig off;  // no certificate: off
  off.identity_ca = "/nonexistent";
  CHECK(error_of(off).empty());
}

TEST_CASE("check_security: a certificate not valid yet says from when", "[security]") {
  const std::string e = error_of(pkis().role("sensor"));
  CHECK_THAT(e, Catch::Matches("certificate .*/sensor\\.pem \\(\"CN=fdi-sensor,O=FDI,C=BR\"\\): not valid yet, only from 20.* UTC"));
}

TEST_CASE("check_security: a CA of the same name is told apart by the signature", "[security]") {
  SecurityConfig s = pkis().role("service");
  s.certificate = (pkis().other / "service.pem").string();
  s.private_key = (pkis().other / "service.key").string();
  CHECK_THAT(error_of(s), Catch::StartsWith("certificate " + s.certificate) && Catch::Contains("does not verify against identity CA"));
  // and the other CA's governance, against our permissions CA
  s = pkis().role("service");
  s.governance = (pkis().other / "governance.p7s").string();
  CHECK_THAT(error_of(s), Catch::StartsWith("governance " + s.governance + ": signature does not verify against permissions CA"));
}

TEST_CASE("check_security: files that do not parse are named with what they should be", "[security]") {
  const fs::path bad = pkis().root / "not_pem.txt";
  write(bad, "hello\n");
  SecurityConfig s = pkis().role("service");
  s.identity_ca = bad.string();
  CHECK_THAT(error_of(s), Catch::StartsWith("identity CA " + bad.string() + ": not a PEM certificate"));
  s = pkis().role("service");
  s.private_key = bad.string();
  CHECK_THAT(error_of(s), Catch::StartsWith("private key " + bad.string() + ": not an unencrypted PEM private key"));
  s = pkis().role("service");
  s.permissions = bad.string();
  CHECK_THAT(error_of(s), Catch::StartsWith("permissions " + bad.string() + ": not an S/MIME signed document"));
  s = pkis().role("service");
  s.governance = (pkis().root / "missing.p7s").string();
  CHECK_THAT(error_of(s), Catch::StartsWith("governance " + s.governance + ": cannot be read"));
}

TEST_CASE("check_security: the grant's subject in another order is refused, as Fast DDS 2.9 does, and said so", "[security]") {
  const fs::path dir = pkis().ours;
  std::string xml = read(dir / "permissions_monitor.xml");
  const std::string rfc = "<subject_name>CN=fdi-monitor,O=FDI,C=BR</subject_name>";
  REQUIRE(xml.find(rfc) != std::string::npos);
  auto signed_with = [&](const std::string& subject, const std::string& name) {
    std::string x = xml;
    x.replace(x.find(rfc), rfc.size(), "<subject_name>" + subject + "</subject_name>");
    write(pkis().root / (name + ".xml"), x);
    const std::string cmd = "openssl smime -sign -text -in '" + (pkis().root / (name + ".xml")).string() + "' -out '" +
                            (pkis().root / (name + ".p7s")).string() + "' -signer '" + (dir / "ca.pem").string() +
                            "' -inkey '" + (dir / "ca.key").string() + "'";
    REQUIRE(std::system(cmd.c_str()) == 0);
    SecurityConfig s = pkis().role("monitor");
    s.permissions = (pkis().root / (name + ".p7s")).string();
    return s;
  };
  // spaces after the commas are fine (Fast DDS trims them)
  CHECK(error_of(signed_with("CN=fdi-monitor, O=FDI, C=BR", "spaced")).empty());
  CHECK_THAT(error_of(signed_with("C=BR, O=FDI, CN=fdi-monitor", "reversed")),
             Catch::Contains("no grant for the subject \"CN=fdi-monitor,O=FDI,C=BR\"") &&
                 Catch::Contains("(it grants \"C=BR, O=FDI, CN=fdi-monitor\"); Fast DDS 2.9 compares the attributes in the "
                                 "certificate's order, CN first"));
  CHECK_THAT(error_of(signed_with("CN=fdi-monitorx,O=FDI,C=BR", "other")), !Catch::Contains("Fast DDS 2.9 compares"));
}

TEST_CASE("check_security: a grant out of its validity is refused", "[security]") {
  const fs::path dir = pkis().ours;
  std::string xml = read(dir / "permissions_service.xml");
  const auto b = xml.find("<not_after>") + 11;
  xml.replace(b, xml.find("</not_after>") - b, "2001-01-01T00:00:00");
  write(pkis().root / "old.xml", xml);
  const std::string cmd = "openssl smime -sign -text -in '" + (pkis().root / "old.xml").string() + "' -out '" +
                          (pkis().root / "old.p7s").string() + "' -signer '" + (dir / "ca.pem").string() + "' -inkey '" +
                          (dir / "ca.key").string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  SecurityConfig s = pkis().role("service");
  s.permissions = (pkis().root / "old.p7s").string();
  CHECK_THAT(error_of(s), Catch::Matches("permissions .*old\\.p7s: the grant for \"CN=fdi-service,O=FDI,C=BR\" is valid from "
                                         ".* to 2001-01-01T00:00:00 \\(UTC\\), not now"));
}

TEST_CASE("check_security: with a domain, the governance and the grant must allow it", "[security]") {
  // the PKIs are for domain 0 only
  CHECK(error_of(pkis().role("service")).empty());
  try {
    check_security(pkis().role("service"), 0);
    SUCCEED("domain 0 allowed");
  } catch (const SecurityError& e) {
    FAIL(e.what());
  }
  std::string e;
  try {
    check_security(pkis().role("service"), 7);
  } catch (const SecurityError& x) {
    e = x.what();
  }
  CHECK_THAT(e, Catch::Matches("governance .*/governance\\.p7s: no domain rule for DDS domain 7 \\(its domains: 0-0\\)"));
  // a governance for every domain, the grant still for domain 0 only
  const fs::path dir = pkis().ours;
  std::string xml = read(dir / "governance.xml");
  const std::string range = "<id_range><min>0</min><max>0</max></id_range>";
  REQUIRE(xml.find(range) != std::string::npos);
  xml.replace(xml.find(range), range.size(), "<id>3</id><id_range><min>5</min><max>9</max></id_range>");
  write(pkis().root / "gov_all.xml", xml);
  const std::string cmd = "openssl smime -sign -text -in '" + (pkis().root / "gov_all.xml").string() + "' -out '" +
                          (pkis().root / "gov_all.p7s").string() + "' -signer '" + (dir / "ca.pem").string() + "' -inkey '" +
                          (dir / "ca.key").string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  SecurityConfig s = pkis().role("service");
  s.governance = (pkis().root / "gov_all.p7s").string();
  e.clear();
  try {
    check_security(s, 7);
  } catch (const SecurityError& x) {
    e = x.what();
  }
  CHECK_THAT(e, Catch::Matches("permissions .*/permissions_service\\.p7s: the grant for \"CN=fdi-service,O=FDI,C=BR\" allows no "
                               "rule on DDS domain 7 \\(its domains: 0-0\\)"));
  e.clear();
  try {
    check_security(s, 4);  // between the governance's id 3 and range 5-9
  } catch (const SecurityError& x) {
    e = x.what();
  }
  CHECK_THAT(e, Catch::Contains("no domain rule for DDS domain 4 (its domains: 3, 5-9)"));
}
