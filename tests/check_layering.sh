#!/usr/bin/env bash
# The module order of CMakeLists.txt, checked on the sources (ctest build.layering, label unit):
#   core -> model -> mesh -> fem -> solve -> io -> sim -> app
# (io needs only core, model and mesh; gis/ and postprocess/ use core, model and io). A module
# includes with "X/..." only itself and the modules below it; all of them share the include
# directory src/, so the compiler would not refuse a backward include, this check does. It also
# keeps each heavy third-party library behind its wall: CGAL in src/mesh, HDF5 and VTK in src/io
# and postprocess/, GDAL and PROJ in gis/ and postprocess/, hypre (with MPI) and SuiteSparse in
# src/solve (the targets that link them, PRIVATE).
# Prints FILE:LINE and the rule for every include that breaks one, and any folder of src/ the
# order leaves out; exits 1 if there is one.
# Usage: check_layering.sh [ROOT]      (default: the checkout this script is in)
#        check_layering.sh --self-test (plants bad includes in a scratch tree, expects them found)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# Folder -> the modules its quoted includes may name ("frana/" is the generated version.hpp,
# part of core).
declare -A allowed=(
    [src/core]="core frana"
    [src/model]="core frana model"
    [src/mesh]="core frana model mesh"
    [src/fem]="core frana model mesh fem"
    [src/solve]="core frana model mesh fem solve"
    [src/io]="core frana model mesh io"
    [src/sim]="core frana model mesh fem solve io sim"
    [gis]="core frana model io gis"
    [postprocess]="core frana model io gis postprocess"
    [src/app]="core frana model mesh fem solve io sim gis postprocess app"
)
# Third-party walls, one a line: the library | the folders that may include it | an extended
# regex of its headers (what follows "#include <").
walls=(
    'CGAL|src/mesh|CGAL/'
    'HDF5|src/io postprocess|hdf5([A-Za-z0-9_]*\.h>|/)|H5[A-Za-z0-9_]*\.h>'
    'VTK|src/io postprocess|vtk[A-Za-z0-9_]*\.h>|vtk-[0-9.]+/'
    'GDAL|gis postprocess|(gdal|ogr|cpl_)[A-Za-z0-9_]*\.h>|gdal/'
    'PROJ|gis postprocess|proj(\.h>|_[A-Za-z0-9_]*\.h>|/)'
    'hypre|src/solve|(HYPRE|_hypre)[A-Za-z0-9_]*\.h>|mpi\.h>'
    'SuiteSparse|src/solve|(cholmod|umfpack|spqr|SuiteSparse_config)[A-Za-z0-9_]*\.h>|suitesparse/'
    'SuiteSparse|src/solve|Eigen/(Cholmod|UmfPack|SPQR)Support>'
)

check() {
    local root=$1 status=0 dir file line text target wall lib folders regex
    local sources=(--include='*.hpp' --include='*.cpp' --include='*.in')
    # A module folder the table does not know would go unchecked.
    for dir in "$root"/src/*/; do
        dir=${dir%/}
        if [ -z "${allowed[${dir#"$root"/}]+x}" ]; then
            echo "${dir#"$root"/}: a module folder this check does not know: give it its place" \
                 "in the order here and its target in CMakeLists.txt"
            status=1
        fi
    done
    for dir in "${!allowed[@]}"; do
        [ -d "$root/$dir" ] || continue
        # Quoted includes: "X/..." with X a module of the folder's list.
        while IFS=: read -r file line text; do
            [[ $text =~ \"([^\"]*)\" ]] && target=${BASH_REMATCH[1]}
            if [[ $target != */* ]]; then
                echo "${file#"$root"/}:$line: #include \"$target\" names no module folder" \
                     "($dir includes \"MODULE/file\", MODULE one of: ${allowed[$dir]})"
                status=1
            elif [[ " ${allowed[$dir]} " != *" ${target%%/*} "* ]]; then
                echo "${file#"$root"/}:$line: #include \"$target\": $dir may include only" \
                     "${allowed[$dir]}"
                status=1
            fi
        done < <(grep -rHnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "${sources[@]}" \
                     "$root/$dir" || true)
        # Third-party headers outside their walls.
        for wall in "${walls[@]}"; do
            lib=${wall%%|*} folders=${wall#*|}
            regex=${folders#*|} folders=${folders%%|*}
            [[ " $folders " == *" $dir "* ]] && continue
            while IFS=: read -r file line text; do
                echo "${file#"$root"/}:$line: ${text#"${text%%#*}"}: $lib belongs in $folders only"
                status=1
            done < <(grep -rHnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*<($regex)" \
                         "${sources[@]}" "$root/$dir" || true)
        done
    done
    return $status
}

self_test() {
    local tmp
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' RETURN
    mkdir -p "$tmp/src/core" "$tmp/src/model" "$tmp/src/io" "$tmp/src/sim" "$tmp/gis"
    printf '#include "core/types.hpp"\n' >"$tmp/src/core/ok.hpp"
    printf '#include "core/types.hpp"\n#include "sim/Simulation.hpp"\n' >"$tmp/src/model/up.hpp"
    printf '#include <hdf5.h>\n#include <vtkNew.h>\n#include "model/x.hpp"\n' >"$tmp/src/io/ok.cpp"
    printf '#include <vtkNew.h>\n  #  include "local.hpp"\n' >"$tmp/src/sim/vtk.cpp"
    printf '#include <CGAL/Delaunay_triangulation_3.h>\n#include <gdal_priv.h>\n' >"$tmp/gis/cgal.cpp"
    mkdir -p "$tmp/src/fem/detail" "$tmp/src/extra"
    printf '#include "io/case_toml.hpp"\n' >"$tmp/src/fem/detail/nested.hpp"
    printf '#include <Eigen/CholmodSupport>\n#include <proj.h>\n' >"$tmp/src/sim/solver.cpp"
    printf '#include <proj.h>\n#include "mesh/TetMesh.hpp"\n' >"$tmp/gis/crs.cpp"
    local out
    if out=$(check "$tmp"); then
        echo "self-test: the planted problems were not found"
        return 1
    fi
    local expected=(
        'src/model/up.hpp:2: #include "sim/Simulation.hpp"'
        'src/sim/vtk.cpp:1: #include <vtkNew.h>: VTK'
        'src/sim/vtk.cpp:2: #include "local.hpp" names no module folder'
        'gis/cgal.cpp:1: #include <CGAL/Delaunay_triangulation_3.h>: CGAL'
        'src/fem/detail/nested.hpp:1: #include "io/case_toml.hpp"'
        'src/extra: a module folder this check does not know'
        'src/sim/solver.cpp:1: #include <Eigen/CholmodSupport>: SuiteSparse'
        'src/sim/solver.cpp:2: #include <proj.h>: PROJ'
        'gis/crs.cpp:2: #include "mesh/TetMesh.hpp"'
    )
    local e
    for e in "${expected[@]}"; do
        if ! grep -qF "$e" <<<"$out"; then
            printf 'self-test: missing "%s" in:\n%s\n' "$e" "$out"
            return 1
        fi
    done
    if [ "$(wc -l <<<"$out")" -ne ${#expected[@]} ]; then
        printf 'self-test: more than the planted problems reported:\n%s\n' "$out"
        return 1
    fi
    echo "self-test: the ${#expected[@]} planted problems are reported, nothing else"
}

if [ "${1:-}" = --self-test ]; then
    self_test
    exit
fi
root=$(cd "${1:-$here/..}" && pwd)
if out=$(check "$root"); then
    echo "layering: every include of src/, gis/ and postprocess/ follows the module order"
else
    sort -t: -k1,1 -k2,2n <<<"$out"
    echo "layering: includes against the module order or a third-party wall (see CMakeLists.txt)"
    exit 1
fi
