#include "app/suite/junit.hpp"

#include <sstream>

#include <fmt/format.h>
#include <pugixml.hpp>

namespace valo::suite {

std::string junitXml(const nlohmann::json& results) {
  const nlohmann::json& summary = results["summary"];
  const std::string suite = results["suite"]["name"].get<std::string>();
  double seconds = 0;
  for (const auto& c : results["cases"]) seconds += c.value("seconds", 0.0);

  pugi::xml_document doc;
  auto decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node suites = doc.append_child("testsuites");
  suites.append_attribute("name") = "valo";
  pugi::xml_node ts = suites.append_child("testsuite");
  for (pugi::xml_node n : {suites, ts}) {
    n.append_attribute("tests") = summary["cases"].get<std::size_t>();
    n.append_attribute("failures") = summary["failed"].get<std::size_t>();
    n.append_attribute("errors") = summary["errors"].get<std::size_t>();
    n.append_attribute("time") = fmt::format("{:.3f}", seconds).c_str();
  }
  ts.prepend_attribute("name") = suite.c_str();
  for (const auto& c : results["cases"]) {
    pugi::xml_node tc = ts.append_child("testcase");
    tc.append_attribute("classname") = fmt::format("valo.{}.{}", suite, c["scene"].get<std::string>()).c_str();
    tc.append_attribute("name") = c["id"].get<std::string>().c_str();
    tc.append_attribute("time") = fmt::format("{:.3f}", c.value("seconds", 0.0)).c_str();
    const std::string status = c.value("status", "error");
    if (status == "error") {
      pugi::xml_node e = tc.append_child("error");
      e.append_attribute("message") = c.value("error", "").c_str();
    } else if (status == "fail") {
      std::string message, text;
      for (const auto& f : c["failures"]) {
        message += (message.empty() ? "" : "; ") + f.get<std::string>();
        text += f.get<std::string>() + "\n";
      }
      pugi::xml_node f = tc.append_child("failure");
      f.append_attribute("message") = message.c_str();
      f.append_attribute("type") = "gate";
      f.append_child(pugi::node_pcdata).set_value(
          (text + fmt::format("gate: {}\nfiles: {}\n", c.value("gate", ""), c["files"].value("strip", ""))).c_str());
    }
  }
  std::ostringstream out;
  doc.save(out, "  ");
  return out.str();
}

}  // namespace valo::suite
