#!/usr/bin/python3
"""Checks a suite's outputs with tools independent of valo: results.json against
docs/results.schema.json (python3-jsonschema, JSON Schema 2020-12), and junit.xml with Python's
XML parser. Prints one JSON object: {"testcases", "failures", "errors", "failure_messages"}; with
"-" for junit.xml (a run's checkpoint has none), {"cases"} only.
Exit 1, with the reason on stderr, when the results do not validate or the XML does not parse."""
import json
import sys
import xml.etree.ElementTree as ET

import jsonschema


def main(schema_file, results_file, junit_file):
    with open(schema_file) as f:
        schema = json.load(f)
    with open(results_file) as f:
        results = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(results), key=lambda e: list(e.path))
    if errors:
        e = errors[0]
        print(f"{results_file}: {'/'.join(map(str, e.path))}: {e.message}", file=sys.stderr)
        return 1
    if junit_file == "-":
        print(json.dumps({"cases": len(results["cases"])}))
        return 0
    root = ET.parse(junit_file).getroot()
    cases = root.findall(".//testcase")
    failures = [f.get("message") for f in root.findall(".//testcase/failure")]
    print(json.dumps({
        "testcases": len(cases),
        "failures": len(failures),
        "errors": len(root.findall(".//testcase/error")),
        "declared_tests": int(root.get("tests")),
        "failure_messages": failures,
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
