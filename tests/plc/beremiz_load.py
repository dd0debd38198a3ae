#!/usr/bin/python3
"""tests/plc/beremiz_load.py BEREMIZ_SOURCE PROJECT.xml OUT.st: a PLCopen XML project opened the way
the Beremiz IDE opens one, for scripts/plc-check (BEREMIZ=...).

Runs Beremiz's own project model, PLCControler.OpenXMLFile (plcopen.LoadProject: its parser built
from its tc6_xml_v201.xsd, which reads an ST body only as <xhtml:p><![CDATA[...]]></xhtml:p>), then
PLCControler.GenerateProgram, which writes the IEC 61131-3 text Beremiz hands to MatIEC on a build.
The editor's GUI is not run: wx and two graphics mixins the model imports are stubbed (the model
only reads constants from them). Beremiz is not part of this repository: pass a checkout of
https://github.com/beremiz/beremiz (Debian's python3-lxml is its one dependency used here).
Exit 1, with Beremiz's message, when the project does not load or no program is generated.
"""
import builtins
import sys
import types


class _Stub(types.ModuleType):
    """Any attribute, call or flag combination: what the model reads of wx at import time."""

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return _Stub(name)

    def __call__(self, *args, **kwargs):
        return _Stub("call")

    def __or__(self, other):
        return 0

    __ror__ = __or__

    def __int__(self):
        return 0


def main():
    source, project, out = sys.argv[1:4]
    sys.path.insert(0, source)
    builtins._ = lambda s: s  # Beremiz installs gettext's _ at start-up
    sys.modules["wx"] = _Stub("wx")
    for name, cls in (("graphics.ToolTipProducer", "ToolTipProducer"), ("graphics.DebugDataConsumer", "DebugDataConsumer")):
        sys.modules[name] = _Stub(name)
        setattr(sys.modules[name], cls, type(cls, (), {}))
    import PLCControler  # noqa: E402 - after the stubs

    controller = PLCControler.PLCControler()
    try:
        error = controller.OpenXMLFile(project)
    except Exception as e:  # Beremiz's loader raises on a body it cannot read
        print(f"beremiz: {project} does not load: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    if error:
        print(f"beremiz: {project} does not load: {error}", file=sys.stderr)
        return 1
    try:
        text, errors, warnings = controller.GenerateProgram(out)
    except Exception as e:  # the codesys form <xhtml xmlns=...> fails here: no <xhtml:p> to read
        print(f"beremiz: no program generated from {project}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    if errors or not text:
        print(f"beremiz: no program generated from {project}: {errors}", file=sys.stderr)
        return 1
    for w in warnings:
        print(f"beremiz: warning: {w}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
