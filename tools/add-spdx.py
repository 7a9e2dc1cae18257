"""Adds an SPDX-License-Identifier line to every source file of the repository that lacks one."""
import os, sys
root = sys.argv[1]
TAG = 'SPDX-License-Identifier: Apache-2.0'
dirs = ['libhairmesh', 'tests', 'bench', 'examples', 'plugins', 'python/src', 'python/hairmesh',
        'python/tests', 'tools', 'scripts', 'cmake', '.ci']
cstyle = ('.cpp', '.hpp', '.inl', '.cc')
cblock = ('.c', '.h', '.h.in')
hashstyle = ('.py', '.pyi', '.cmake', '.sh', '.txt', '.in')
count = 0
for d in dirs:
    for dp, dn, fn in os.walk(os.path.join(root, d)):
        if 'bad_tree' in dp: continue
        for f in fn:
            p = os.path.join(dp, f)
            name = f
            if name.endswith('.h.in') or name.endswith(cblock):
                line = '/* ' + TAG + ' */\n'
            elif name.endswith(cstyle):
                line = '// ' + TAG + '\n'
            elif name.endswith(hashstyle) or name == 'CMakeLists.txt' or os.access(p, os.X_OK) and open(p,'rb').read(2) == b'#!':
                line = '# ' + TAG + '\n'
            else:
                continue
            if name.endswith('.txt') and name != 'CMakeLists.txt': continue
            s = open(p).read()
            if TAG in s[:300]: continue
            if s.startswith('#!'):
                nl = s.index('\n') + 1
                s = s[:nl] + line + s[nl:]
            else:
                s = line + s
            open(p, 'w').write(s)
            count += 1
print(count, 'files tagged')
