# cmake -DIN=file -DOUT=file.cpp -DID=identifier -P embed_file.cmake
file(READ "${IN}" text)
set(delim "rtigen_kernel")
file(WRITE "${OUT}" "// Generated from ${IN}; do not edit.\nnamespace rtigen::kernels {\nextern const char* const kernel_${ID};\nconst char* const kernel_${ID} = R\"${delim}(${text})${delim}\";\n}\n")
