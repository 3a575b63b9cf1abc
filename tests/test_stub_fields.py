"""The stub's properties of the core's classes are the binding's field lists (one definition)."""

from flexlv import _core, _stubgen


def test_every_listed_class_has_its_fields_in_the_stub():
    fields = _stubgen.field_classes()
    # the classes whose getters the binding writes from one list
    assert {"CriticalThrust", "FlightPlant", "ModalTrajectory", "RitzModel"} <= set(fields)
    assert _stubgen.differences(_stubgen.STUB.read_text(), fields) == []


def test_the_fields_are_the_runtime_getters():
    for name, fields in _stubgen.field_classes().items():
        cls = getattr(_core, name)
        for field, _ in fields:
            # a getter, or the read-only member of a `get_all` field
            kind = type(vars(cls)[field]).__name__
            assert kind in {"getset_descriptor", "member_descriptor"}, (name, field, kind)


def test_a_stub_that_differs_is_reported_and_rewritten():
    fields = {"CriticalThrust": [("thrust", "float"), ("kind", "str")]}
    stub = (
        "class CriticalThrust:\n"
        '    """doc"""\n\n'
        "    @property\n    def thrust(self) -> int: ...\n"
        "    def __repr__(self) -> str: ...\n"
    )
    diff = _stubgen.differences(stub, fields)
    assert len(diff) == 1 and diff[0].startswith("CriticalThrust:")
    new = _stubgen.written(stub, fields)
    assert _stubgen.differences(new, fields) == []
    assert '"""doc"""' in new and "def __repr__(self) -> str: ..." in new


def test_the_python_result_has_the_core_fields():
    import dataclasses

    import flexlv

    python = [f.name for f in dataclasses.fields(flexlv.CriticalThrust)]
    assert python == [f for f, _ in _core.CriticalThrust._fields]
