from setuptools import find_packages, setup

PACKAGE = "coquad_viz"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/layouts", ["layouts/coquad.json"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="coquad maintainers",
    maintainer_email="maintainers@coquad.org",
    description="The live view: the graph's topics on a Foxglove WebSocket server.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["viz = coquad_viz.viz_node:main"]},
)
