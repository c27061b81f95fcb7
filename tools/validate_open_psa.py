"""Validates fdcert's Open-PSA files against a RELAX NG schema of the Model Exchange Format.

fdcert does not ship a schema (the MEF schema and SCRAM's are other projects' files). Give one:
  - SCRAM's input schema, share/input.rng of https://github.com/rakhimov/scram, or
  - the MEF's own, mef/schema/mef.rnc of https://github.com/open-psa/mef, converted with
    `pip install rnc2rng; rnc2rng mef.rnc mef.rng` (run inside mef/schema/ so its includes resolve).

Usage (needs `pip install lxml`):
  fdcert certify examples/certify_iid.toml --open-psa certify_iid.xml
  python tools/validate_open_psa.py SCHEMA.rng certify_iid.xml [more.xml ...]

Prints one line per file and exits 1 if any file is invalid.
"""

import sys

from lxml import etree


def main(argv: list[str]) -> int:
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    schema = etree.RelaxNG(etree.parse(argv[1]))
    invalid = 0
    for path in argv[2:]:
        if schema.validate(etree.parse(path)):
            print(f"{path}: valid")
        else:
            invalid += 1
            print(f"{path}: INVALID: {schema.error_log.last_error}")
    return 1 if invalid else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
