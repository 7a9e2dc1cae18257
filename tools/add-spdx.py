# SPDX-License-Identifier: Apache-2.0
"""Adds an SPDX-License-Identifier line to every source, script and build file of the
repository that lacks one (tests/architecture/check_sources.cmake checks it):
    python3 tools/add-spdx.py ."""
import os
import sys

TAG = 'SPDX-License-Identifier: Apache-2.0'
DIRS = ['libhairmesh', 'tests', 'bench', 'examples', 'plugins', 'python/src', 'python/hairmesh',
        'python/tests', 'tools', 'scripts', 'cmake', '.ci', 'fixtures']
CPP = ('.cpp', '.hpp', '.inl', '.cc')
C = ('.c', '.h', '.h.in')
HASH = ('.py', '.pyi', '.cmake', '.sh', '.in')


def comment_for(path):
    name = os.path.basename(path)
    if name.endswith(C):
        return '/* ' + TAG + ' */\n'
    if name.endswith(CPP):
        return '// ' + TAG + '\n'
    if name.endswith(HASH) or name == 'CMakeLists.txt':
        return '# ' + TAG + '\n'
    with open(path, 'rb') as f:
        if os.access(path, os.X_OK) and f.read(2) == b'#!':
            return '# ' + TAG + '\n'
    return None


def files(root):
    # Build files at the top of folders that are not walked.
    yield os.path.join(root, 'CMakeLists.txt')
    yield os.path.join(root, 'python', 'CMakeLists.txt')
    for d in DIRS:
        for dp, _, names in os.walk(os.path.join(root, d)):
            if 'bad_tree' in dp:
                continue
            for n in names:
                yield os.path.join(dp, n)


def main(root):
    count = 0
    for p in files(root):
        line = comment_for(p)
        if not line:
            continue
        s = open(p).read()
        if TAG in s[:300]:
            continue
        if s.startswith('#!'):
            nl = s.index('\n') + 1
            s = s[:nl] + line + s[nl:]
        else:
            s = line + s
        open(p, 'w').write(s)
        count += 1
    print(count, 'files tagged')


main(sys.argv[1])
