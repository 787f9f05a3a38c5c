"""What the import-linter contracts of pyproject.toml cannot see (``lint-imports`` in .ci/run checks
the layers and the cycles between sibling modules): a module importing a package that contains it
while that package's ``__init__`` imports the module back, a cycle through the ``__init__``
(0.1.0's ``trajectories`` <-> its submodules, ``results`` -> the package root for ``__version__``)."""

import grimp


def test_no_cycle_through_a_package_init():
    graph = grimp.build_graph("aerobalance")
    cycles = []
    for module in sorted(graph.modules):
        for package in graph.find_modules_directly_imported_by(module):
            if module.startswith(package + "."):
                back = graph.find_shortest_chain(importer=package, imported=module)
                if back:
                    cycles.append(" -> ".join((module,) + back))
    assert cycles == []
